// `dp` (DP-MBLR) measured against the goals, `opt` on small m to explain the savings,
// and `mcts` on the general cost.
//   1. time of dp with k = 2, 3 on 1D m = 100 and 2D m = 100 (goal < 1 s), 1D m = 1000 with
//      k = 2 (goal < 10 s); mean saving against one buffer (paper: 1D 25-30% for k = 2, 30-35%
//      for k = 3; 2D 15-20% and 20-25%);
//   2. dp and opt against one buffer on small m, where opt is exact;
//   3. mcts (3000 rollouts, warm start off and on) against the single-buffer plan, for
//      c_p : c_t = 1 : 1 and 1 : 1e5.
// Usage: lattice_bench [--quick] [--seed S]. Every plan is re-checked by the validator.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/dp.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

using namespace rearrange;
using namespace rearrange::lattice;

namespace {

int g_invalid = 0;

Plan solve(const std::string& planner, const Instance& inst, std::uint64_t seed,
           const Termination& term = Termination::timeLimit(600)) {
  Rng rng(seed);
  Plan p = latticePlanners().create(planner)->solve(inst, term, rng);
  const ValidationResult v = validatePlan(inst, p.operations);
  if (p.status != SolveStatus::kSolved || !v.valid || std::abs(v.cost.total - p.cost.total) > 1e-6) {
    ++g_invalid;
    std::fprintf(stderr, "INVALID %s plan: %s\n", planner.c_str(), v.reason.c_str());
  }
  return p;
}

Instance instanceFor(int dim, int m, int k, double cp, double ct, std::uint64_t seed) {
  Rng rng(seed);
  const int side = static_cast<int>(std::ceil(std::sqrt(m)));
  return generateInstance(dim == 1 ? GeneratorDef{1, m, k, cp, ct} : GeneratorDef{side, side, k, cp, ct}, rng);
}

double counter(const Plan& p, const char* key) {
  auto it = p.stats.counters.find(key);
  return it == p.stats.counters.end() ? 0.0 : it->second;
}

void dpTable(int trials, std::uint64_t seed) {
  struct Row {
    int dim, m, k;
    double goal_s;
    const char* band;
  };
  const std::vector<Row> rows = {
      {1, 100, 2, 1, "25-30%"},  {1, 100, 3, 1, "30-35%"}, {2, 100, 2, 1, "15-20%"},
      {2, 100, 3, 1, "20-25%"},  {1, 1000, 2, 10, "25-30%"}, {1, 1000, 3, 10, "30-35%"},
      {2, 1000, 2, 10, "15-20%"},
  };
  std::printf("## dp: time and saving against one buffer (%d instances per row, seed %llu)\n", trials,
              static_cast<unsigned long long>(seed));
  std::printf("%4s %5s %2s %9s %9s %6s %9s %9s %8s %9s %9s %8s\n", "dim", "m", "k", "mean_s", "max_s",
              "goal", "saving", "merge_only", "paper", "beats_1", "fallback", "D_k/D_1");
  for (const Row& r : rows) {
    double sum_t = 0, max_t = 0, saving = 0, merge_saving = 0, ratio = 0;
    int beats = 0, fallback = 0;
    for (int t = 0; t < trials; ++t) {
      const Instance inst = instanceFor(r.dim, r.m, r.k, 1, 1, deriveSeed(seed, 1000000 * r.dim + 1000 * r.m + t));
      const Plan p = solve("dp", inst, 1);
      const double d1 = counter(p, "single_distance");
      sum_t += p.stats.planning_time_s;
      max_t = std::max(max_t, p.stats.planning_time_s);
      if (d1 > 0) {
        ratio += p.cost.distance / d1;
        saving += 1 - p.cost.distance / d1;
        merge_saving += 1 - std::min(d1, counter(p, "merge_distance")) / d1;
      } else {
        ratio += 1;
      }
      beats += p.cost.distance < d1 - 1e-9;
      fallback += counter(p, "memory_fallback") > 0;
    }
    std::printf("%4d %5d %2d %9.4f %9.4f %5.0fs %8.1f%% %8.1f%% %8s %6d/%-2d %6d/%-2d %8.4f\n", r.dim,
                r.dim == 1 ? r.m : static_cast<int>(std::pow(std::ceil(std::sqrt(r.m)), 2)), r.k,
                sum_t / trials, max_t, r.goal_s, 100 * saving / trials, 100 * merge_saving / trials,
                r.band, beats, trials, fallback, trials, ratio / trials);
  }
  std::printf("(saving: mean 1 - D_dp / D_1, D_1 the single-buffer plan (1D: optimal D*_1);\n"
              " merge_only: the first DP merge, before entry refinement; beats_1: instances where\n"
              " the merge beat the single-buffer plan; fallback: memory budget fallback used.)\n\n");
}

void optTable(int trials, std::uint64_t seed) {
  std::printf("## dp and opt (exact at N = N*) against one buffer on small m (%d instances)\n", trials);
  std::printf("%4s %4s %2s %10s %10s %10s %8s %9s\n", "dim", "m", "k", "dp_saving", "opt_saving",
              "dp/opt", "proved", "opt_s");
  for (int dim : {1, 2})
    for (int m : dim == 1 ? std::vector<int>{8, 12, 16} : std::vector<int>{9, 16})
      for (int k : {2, 3}) {
        double sdp = 0, sopt = 0, gap = 0, secs = 0;
        int proved = 0;
        for (int t = 0; t < trials; ++t) {
          const Instance inst = instanceFor(dim, m, k, 1, 1, deriveSeed(seed, 7000000 + 1000 * (10 * dim + m) + t));
          const Plan dp = solve("dp", inst, 1), opt = solve("opt", inst, 1);
          const double d1 = counter(dp, "single_distance");
          secs += opt.stats.planning_time_s;
          proved += counter(opt, "proved_optimal") > 0;
          if (d1 <= 0) {
            gap += 1;
            continue;
          }
          sdp += 1 - dp.cost.distance / d1;
          sopt += 1 - opt.cost.distance / d1;
          gap += opt.cost.distance > 0 ? dp.cost.distance / opt.cost.distance : 1;
        }
        std::printf("%4d %4d %2d %9.1f%% %9.1f%% %10.4f %5d/%-2d %9.3f\n", dim, m, k, 100 * sdp / trials,
                    100 * sopt / trials, gap / trials, proved, trials, secs / trials);
      }
  std::printf("\n");
}

void mctsTable(int trials, std::uint64_t seed) {
  std::printf("## mcts (3000 rollouts) on J = c_p N + c_t D, as a fraction of the single-buffer plan's J\n");
  std::printf("%4s %4s %2s %9s %11s %11s %11s %8s\n", "dim", "m", "k", "cp:ct", "mcts_cold", "mcts_warm",
              "dp", "N>N*");
  for (double ct : {1.0, 1e5})
    for (int dim : {1, 2})
      for (int k : {2, 3}) {
        const int m = dim == 1 ? 12 : 16;
        double cold = 0, warm = 0, dpr = 0;
        int extra = 0;
        for (int t = 0; t < trials; ++t) {
          const Instance inst = instanceFor(dim, m, k, 1, ct, deriveSeed(seed, 9000000 + 1000 * (10 * dim + k) + t));
          const Plan single = solve("single", inst, 1);
          if (single.cost.total <= 0) {
            cold += 1, warm += 1, dpr += 1;
            continue;
          }
          Rng rng(deriveSeed(seed, t));
          const auto run = [&](const char* opt) {
            Rng r(deriveSeed(seed, t));
            Plan p = latticePlanners().create("mcts", {opt})->solve(inst, Termination::iterations(3000), r);
            if (!validatePlan(inst, p.operations).valid) ++g_invalid;
            return p;
          };
          const Plan c = run("warm_start=false"), w = run("warm_start=true");
          cold += c.cost.total / single.cost.total;
          warm += w.cost.total / single.cost.total;
          dpr += solve("dp", inst, 1).cost.total / single.cost.total;
          extra += w.cost.operations > minOperations(inst);
        }
        std::printf("%4d %4d %2d %9s %11.4f %11.4f %11.4f %5d/%-2d\n", dim, m, k, ct == 1 ? "1:1" : "1:1e5",
                    cold / trials, warm / trials, dpr / trials, extra, trials);
      }
  std::printf("(mcts_cold: search alone; mcts_warm: dp's plan offered first; N>N*: warm plans with\n"
              " more than N* operations, i.e. where extra pick-n-swaps paid for less travel.)\n");
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::stoull(argv[++i]);
    else {
      std::fprintf(stderr, "usage: lattice_bench [--quick] [--seed S]\n");
      return 2;
    }
  }
  std::printf("# lattice_bench seed=%llu%s\n\n", static_cast<unsigned long long>(seed), quick ? " quick" : "");
  dpTable(quick ? 5 : 30, seed);
  optTable(quick ? 5 : 20, seed);
  mctsTable(quick ? 3 : 10, seed);
  if (g_invalid) std::printf("\n%d INVALID PLANS\n", g_invalid);
  return g_invalid ? 1 : 0;
}
