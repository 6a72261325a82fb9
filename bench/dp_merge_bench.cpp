// DP-MBLR's merge at the size of issue #18 item 5: `dp` with three buffers on seeded 1D m = 1000
// instances, run by two builds of the command line (`--before`, e.g. main's; `--after`, this
// build's by default) on the same instances, one after the other per instance, so both see the
// same machine load. Per build it prints the memory-budget fallbacks, the buffers merged, the
// merge's memory (the `merge_table_bytes` counter: the table of the merge that ran), the peak
// resident memory of the whole planning process, planning time per instance (median, max) and
// the mean distance; then whether the after plan costs the same as the before plan on every
// instance where the before build did not fall back (it must: the merge is exact).
// Instances are those of lattice_bench's 1D rows (seed derived from (S, 1000000 + 1000 m + i)).
// Usage: dp_merge_bench [--before BIN] [--after BIN] [--instances N] [--m M] [--buffers K]
//                       [--budget-mb MB] [--seed S] [--time-limit SEC (600)] [--per-instance]
// Exit 0, 1 when a run failed or the costs differ, 2 on a bad flag.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"

using namespace rearrange;
using namespace rearrange::lattice;

namespace {

struct Run {
  bool ok = false;
  double planning_s = 0, wall_s = 0, distance = 0, merge_bytes = 0, peak_rss_bytes = 0;
  int buffers_merged = 0;
  bool fallback = false;
  bool merge_stopped = false;  // the time limit stopped the last merge (no buffers_merged)
};

double counter(const Plan& p, const char* key) {
  const auto it = p.stats.counters.find(key);
  return it == p.stats.counters.end() ? 0.0 : it->second;
}

// `bin lattice plan instance --planner dp ...` in a child; its peak memory from wait4
Run planWith(const std::string& bin, const std::string& instance, const std::string& plan_path,
             int budget_mb, int time_limit_s) {
  Run r;
  const std::string budget = "memory_budget_mb=" + std::to_string(budget_mb);
  std::vector<std::string> args = {
      bin,         "lattice", "plan",         instance,
      "--planner", "dp",      "--time-limit", std::to_string(time_limit_s),
      "--option",  budget,    "-o",           plan_path};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::filesystem::remove(plan_path);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) return r;
  if (pid == 0) {
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null) ::dup2(::fileno(null), 1), ::dup2(::fileno(null), 2);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (::wait4(pid, &status, 0, &usage) != pid) return r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_rss_bytes = static_cast<double>(usage.ru_maxrss) * 1024;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "%s on %s: exit status %d\n", bin.c_str(), instance.c_str(), status);
    return r;
  }
  Plan p;
  try {
    p = readPlanFile(plan_path);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s on %s: %s\n", bin.c_str(), instance.c_str(), e.what());
    return r;
  }
  r.ok = p.status == SolveStatus::kSolved;
  r.merge_stopped = p.stats.counters.count("buffers_merged") == 0;
  r.planning_s = p.stats.planning_time_s;
  r.distance = p.cost.distance;
  r.merge_bytes = counter(p, "merge_table_bytes");
  r.buffers_merged = static_cast<int>(counter(p, "buffers_merged"));
  r.fallback = counter(p, "memory_fallback") > 0;
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

void summary(const char* name, const std::vector<Run>& runs) {
  int fallbacks = 0, min_merged = 1 << 30, merge_stopped = 0;
  double max_merge = 0, max_rss = 0, max_t = 0, sum_d = 0;
  std::vector<double> times;
  for (const Run& r : runs) {
    fallbacks += r.fallback;
    merge_stopped += r.merge_stopped;
    if (!r.merge_stopped) min_merged = std::min(min_merged, r.buffers_merged);
    max_merge = std::max(max_merge, r.merge_bytes);
    max_rss = std::max(max_rss, r.peak_rss_bytes);
    max_t = std::max(max_t, r.planning_s);
    sum_d += r.distance;
    times.push_back(r.planning_s);
  }
  std::printf("%-7s %6d/%-3zu %11d %15.1f %13.1f %10.3f %8.3f %12.1f\n", name, fallbacks,
              runs.size(), min_merged, max_merge / (1 << 20), max_rss / (1 << 20), median(times),
              max_t, sum_d / runs.size());
  if (merge_stopped)
    std::printf(
        "%-7s %d runs: the time limit stopped the last merge; the plan is the best offered "
        "before\n",
        name, merge_stopped);
}

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(
      stderr,
      "dp_merge_bench: %s\nusage: dp_merge_bench [--before BIN] [--after BIN] [--instances N] "
      "[--m M] [--buffers K] [--budget-mb MB] [--seed S] [--time-limit SEC] [--per-instance]\n",
      problem.c_str());
  std::exit(2);
}

long long intFlag(const char* flag, const char* value, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(value, &end, 10);
  if (errno || end == value || *end || v < lo || v > hi)
    usage(std::string(flag) + ": must be an integer in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "], got '" + value + "'");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string before, after = (std::filesystem::path(argv[0]).parent_path() / "rearrange").string();
  int instances = 30, m = 1000, buffers = 3, budget_mb = 512, time_limit_s = 600;
  std::uint64_t seed = 1;
  bool per_instance = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--per-instance") {
      per_instance = true;
    } else if (a == "--before" || a == "--after" || a == "--instances" || a == "--m" ||
               a == "--buffers" || a == "--budget-mb" || a == "--seed" || a == "--time-limit") {
      if (!has_value) usage(a + ": needs a value");
      const char* v = argv[++i];
      if (a == "--before")
        before = v;
      else if (a == "--after")
        after = v;
      else if (a == "--instances")
        instances = static_cast<int>(intFlag("--instances", v, 1, 10000));
      else if (a == "--m")
        m = static_cast<int>(intFlag("--m", v, 2, 1000000));
      else if (a == "--buffers")
        buffers = static_cast<int>(intFlag("--buffers", v, 2, 1024));
      else if (a == "--time-limit")
        time_limit_s = static_cast<int>(intFlag("--time-limit", v, 1, 86400));
      else if (a == "--budget-mb")
        budget_mb = static_cast<int>(intFlag("--budget-mb", v, 0, 1 << 20));
      else
        seed = static_cast<std::uint64_t>(intFlag("--seed", v, 0, (1LL << 62)));
    } else {
      usage("unknown argument '" + a + "'");
    }
  }
  for (const auto& [flag, bin] :
       {std::pair<const char*, std::string>{"--before", before}, {"--after", after}})
    if (!bin.empty() && ::access(bin.c_str(), X_OK) != 0)
      usage(std::string(flag) + ": not an executable file: '" + bin + "'");

  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / ("dp_merge_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  std::printf(
      "## dp, %d buffers, 1D m = %d, %d instances (seed %llu), memory_budget_mb=%d, time limit %d "
      "s\n",
      buffers, m, instances, static_cast<unsigned long long>(seed), budget_mb, time_limit_s);
  std::printf("before: %s\nafter:  %s\n\n", before.empty() ? "(not run)" : before.c_str(),
              after.c_str());
  if (per_instance)
    std::printf("%4s %7s %7s %9s %9s %9s %9s %12s\n", "i", "build", "merged", "fallback",
                "merge_MiB", "rss_MiB", "time_s", "distance");
  std::vector<Run> runs_before, runs_after;
  int failed = 0, same = 0, comparable = 0;
  for (int i = 0; i < instances; ++i) {
    Rng rng(deriveSeed(seed, 1000000 + 1000 * static_cast<std::uint64_t>(m) + i));
    const Instance inst = generateInstance(GeneratorDef{1, m, buffers, 1, 1}, rng);
    const std::string path = (tmp / ("instance_" + std::to_string(i) + ".json")).string();
    std::ofstream(path) << toText(instanceToJson(inst)) << "\n";
    std::optional<Run> b;
    if (!before.empty())
      b = planWith(before, path, (tmp / "before.plan.json").string(), budget_mb, time_limit_s);
    const Run a =
        planWith(after, path, (tmp / "after.plan.json").string(), budget_mb, time_limit_s);
    for (const auto& [name, r] :
         {std::pair<const char*, const Run*>{"before", b ? &*b : nullptr}, {"after", &a}}) {
      if (!r) continue;
      failed += !r->ok;
      if (per_instance)
        std::printf("%4d %7s %7d %9d %9.1f %9.1f %9.3f %12.1f\n", i, name, r->buffers_merged,
                    r->fallback ? 1 : 0, r->merge_bytes / (1 << 20), r->peak_rss_bytes / (1 << 20),
                    r->planning_s, r->distance);
    }
    if (b) {
      runs_before.push_back(*b);
      if (b->ok && a.ok && !b->fallback && !b->merge_stopped && !a.merge_stopped) {
        ++comparable;
        if (a.distance == b->distance)
          ++same;
        else
          std::fprintf(stderr, "instance %d: before %.17g, after %.17g\n", i, b->distance,
                       a.distance);
      }
    }
    runs_after.push_back(a);
  }
  std::filesystem::remove_all(tmp);

  std::printf("%-7s %10s %11s %15s %13s %10s %8s %12s\n", "build", "fallbacks", "min_merged",
              "merge_MiB_max", "peak_RSS_MiB", "median_s", "max_s", "mean_dist");
  if (!runs_before.empty()) summary("before", runs_before);
  summary("after", runs_after);
  std::printf(
      "(fallbacks: instances where dp merged fewer buffers for the memory budget; min_merged: the\n"
      " fewest buffers merged, min(%d, cycles) without a fallback; merge_MiB_max: largest\n"
      " merge_table_bytes, the merge that ran; peak_RSS_MiB: largest resident memory of the "
      "planning\n"
      " process; times: the planner's planning_time_s)\n",
      buffers);
  if (!runs_before.empty())
    std::printf("same distance as before on %d of %d instances where before did not fall back\n",
                same, comparable);
  if (failed) std::printf("%d runs FAILED\n", failed);
  return failed || same != comparable ? 1 : 0;
}
