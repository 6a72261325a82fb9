// `dp` (DP-MBLR) at the size where its merge table is largest: 1D m = 1000 with k = 2 and 3,
// per instance: whether the memory budget made it merge fewer buffers (memory_fallback), the
// buffers merged, the merge table's bytes, planning time, distance and D / D*_1. Goal (issue 18):
// k = 3 merged on every instance within the 512 MiB budget, at most 10 s each.
// The instances are lattice_bench's dp rows (1D, m, instance t: seed deriveSeed(S, 1000000 +
// 1000 m + t)), so the two programs' fallback counts agree. Uses the public planner API only, so
// the same file built against another checkout's library gives that checkout's figures.
// After the random instances, one adversarial instance per k: the m / 2 two-cycles (l, l + m / 2),
// one cycle group whose N* = 3m / 2 splits evenly, the largest merge table m cells can ask for.
// Usage: lattice_dp_bench [--instances N] [--m M] [--seed S] [--buffers K]... (default 30,
// 1000, 1, 2 and 3). Every plan is re-checked by the validator; exit 1 on an invalid plan.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

using namespace rearrange;
using namespace rearrange::lattice;

namespace {

double counter(const Plan& p, const char* key) {
  auto it = p.stats.counters.find(key);
  return it == p.stats.counters.end() ? 0.0 : it->second;
}

double peakRssMib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

// Cells 1..m, the 2-cycles (l, l + m / 2) for l <= m / 2 (the last cell fixed when m is odd).
Instance pairedInstance(int m, int k) {
  InstanceDef d;
  d.rows = 1;
  d.cols = m;
  d.buffers = k;
  d.start.resize(m);
  d.goal.resize(m);
  const int h = m / 2;
  for (int c = 1; c <= m; ++c) {
    d.goal[c - 1] = c;
    d.start[c - 1] = c > 2 * h ? c : c <= h ? c + h : c - h;
  }
  return Instance::create(std::move(d));
}

}  // namespace

int main(int argc, char** argv) {
  int instances = 30, m = 1000;
  std::uint64_t seed = 1;
  std::vector<int> buffers;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--instances") && has_value) instances = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--m") && has_value) m = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && has_value) seed = std::stoull(argv[++i]);
    else if (!std::strcmp(argv[i], "--buffers") && has_value) buffers.push_back(std::stoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: lattice_dp_bench [--instances N] [--m M] [--seed S] [--buffers K]...\n");
      return 2;
    }
  }
  if (buffers.empty()) buffers = {2, 3};
  if (instances < 1 || m < 2) {
    std::fprintf(stderr, "lattice_dp_bench: --instances must be >= 1 and --m >= 2\n");
    return 2;
  }
  std::printf("# lattice_dp_bench: dp, 1D m = %d, %d instances, seed %llu, default options "
              "(memory_budget_mb 512)\n\n",
              m, instances, static_cast<unsigned long long>(seed));
  int invalid = 0;
  struct Summary {
    int k, fallbacks;
    double max_mib, mean_s, max_s, mean_ratio;
    bool adv_fallback;
    double adv_mib, adv_s;
  };
  std::vector<Summary> summaries;
  for (int k : buffers) {
    std::printf("## k = %d\n%4s %8s %6s %10s %8s %9s %9s\n", k, "inst", "fallback", "merged",
                "table_MiB", "time_s", "distance", "D/D*_1");
    Summary s{k, 0, 0, 0, 0, 0, false, 0, 0};
    for (int t = 0; t <= instances; ++t) {
      const bool adversarial = t == instances;
      Rng gen(deriveSeed(seed, 1000000 + 1000 * static_cast<std::uint64_t>(m) + t));
      const Instance inst = adversarial ? pairedInstance(m, k) : generateInstance(GeneratorDef{1, m, k, 1, 1}, gen);
      Rng rng(1);
      const Plan p = latticePlanners().create("dp")->solve(inst, Termination::timeLimit(600), rng);
      const ValidationResult v = validatePlan(inst, p.operations);
      if (p.status != SolveStatus::kSolved || !v.valid || p.cost.operations != minOperations(inst)) {
        ++invalid;
        std::fprintf(stderr, "INVALID plan on instance %d, k = %d: %s\n", t, k, v.reason.c_str());
      }
      const bool fallback = counter(p, "memory_fallback") > 0;
      const double mib = counter(p, "merge_table_bytes") / (1024.0 * 1024.0);
      const double d1 = optimalSingleBufferDistance1D(inst);
      const double ratio = d1 > 0 ? p.cost.distance / d1 : 1.0;
      if (adversarial) {
        std::printf("%4s %8s %6d %10.1f %8.3f %9.0f %9.4f  (2-cycles (l, l + m/2), not in the summary)\n",
                    "adv", fallback ? "yes" : "no", static_cast<int>(counter(p, "buffers_merged")), mib,
                    p.stats.planning_time_s, p.cost.distance, ratio);
        s.adv_s = p.stats.planning_time_s;
        s.adv_mib = mib;
        s.adv_fallback = fallback;
        continue;
      }
      std::printf("%4d %8s %6d %10.1f %8.3f %9.0f %9.4f\n", t, fallback ? "yes" : "no",
                  static_cast<int>(counter(p, "buffers_merged")), mib, p.stats.planning_time_s,
                  p.cost.distance, ratio);
      s.fallbacks += fallback;
      s.max_mib = std::max(s.max_mib, mib);
      s.mean_s += p.stats.planning_time_s / instances;
      s.max_s = std::max(s.max_s, p.stats.planning_time_s);
      s.mean_ratio += ratio / instances;
    }
    summaries.push_back(s);
    std::printf("\n");
  }
  std::printf("## summary (goal for k = 3: no fallback, table <= 512 MiB, time <= 10 s)\n");
  std::printf("%2s %10s %14s %8s %8s %12s %13s %8s %6s\n", "k", "fallbacks", "max_table_MiB", "mean_s",
              "max_s", "mean_D/D*_1", "adv_fallback", "adv_MiB", "adv_s");
  for (const Summary& s : summaries)
    std::printf("%2d %7d/%-2d %14.1f %8.3f %8.3f %12.4f %13s %8.1f %6.3f\n", s.k, s.fallbacks, instances,
                s.max_mib, s.mean_s, s.max_s, s.mean_ratio, s.adv_fallback ? "yes" : "no", s.adv_mib,
                s.adv_s);
  std::printf("peak RSS of this process: %.0f MiB\n", peakRssMib());
  if (invalid) std::printf("\n%d INVALID PLANS\n", invalid);
  return invalid ? 1 : 0;
}
