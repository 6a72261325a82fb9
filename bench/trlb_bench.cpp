// TRLB on the public TRLB disk suite: ordered pairs (a, a+1) of each (D, n) folder, a time cap
// per instance, one row per (D, n): solved/total, median / p95 / worst planning time, actions
// per object, cost over lower bound, peak memory. With --itrlb: Iterative TRLB's best cost after
// 1 s and after the cap, as a ratio to single-shot TRLB's, for both robots.
//
//   trlb_bench [--data DIR] [--densities 0.2,0.3] [--objects 10,20] [--pairs K] [--cap SEC]
//              [--robot stationary|mobile] [--seed S] [--itrlb] [--per-pair] [--repeat R]
//              [--option NAME=VALUE]...
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/trlb_import.h"
#include "rearrange/tabletop/validator.h"

namespace tt = rearrange::tabletop;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

double peakMemoryMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

std::string pairPath(const std::string& data, const std::string& d, const std::string& n, int id) {
  return data + "/D=" + d + "/n=" + n + "/" + std::to_string(id) + "_" + n + "_" + d + ".json";
}

// Best cost in a trace at or before `seconds` (infinity when none).
double bestAt(const tt::Plan& plan, double seconds) {
  double best = std::numeric_limits<double>::infinity();
  for (const tt::TracePoint& p : plan.stats.trace)
    if (p.seconds <= seconds) best = std::min(best, p.cost);
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = std::string(REARRANGE_SHARED_DATA) + "/trlb-disks";
  std::vector<std::string> densities = {"0.2", "0.3", "0.4", "0.5"};
  std::vector<std::string> objects = {"10", "20", "30", "40", "50", "60", "80", "100"};
  int pairs = 9;
  double cap = 10.0;
  std::uint64_t seed = 1;
  bool itrlb = false;
  bool per_pair = false;  // one line per pair too: time, actions and the planner's counters
  int repeat = 1;  // runs per pair, same seed (the same plan): the fastest is its time
  std::vector<std::string> overrides;  // planner options NAME=VALUE
  tt::RobotType robot = tt::RobotType::kStationary;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s: needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data")
      data = value();
    else if (a == "--densities")
      densities = split(value());
    else if (a == "--objects")
      objects = split(value());
    else if (a == "--pairs")
      pairs = std::atoi(value().c_str());
    else if (a == "--cap")
      cap = std::atof(value().c_str());
    else if (a == "--seed")
      seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--robot")
      robot = tt::parseRobotType(value(), "--robot");
    else if (a == "--itrlb")
      itrlb = true;
    else if (a == "--per-pair")
      per_pair = true;
    else if (a == "--repeat")
      repeat = std::max(1, std::atoi(value().c_str()));
    else if (a == "--option")
      overrides.push_back(value());
    else {
      std::fprintf(stderr,
                   "usage: trlb_bench [--data DIR] [--densities L] [--objects L] [--pairs K] "
                   "[--cap SEC] [--robot R] [--seed S] [--itrlb] [--option NAME=VALUE]...\n");
      return a == "--help" ? 0 : 2;
    }
  }
  if (!fs::is_directory(data)) {
    std::printf("trlb_bench: %s is absent; nothing to measure\n", data.c_str());
    return 0;
  }
  const auto& registry = tt::tabletopPlanners();
  std::printf(
      "# trlb_bench: data %s, pairs (a, a+1) a < %d, cap %.1f s, seed %llu, robot %s, "
      "time = fastest of %d runs\n",
      data.c_str(), pairs, cap, static_cast<unsigned long long>(seed),
      itrlb ? "both" : tt::robotTypeName(robot), repeat);

  if (itrlb) {
    std::printf("%-5s %-4s %-11s %6s %12s %12s %12s\n", "D", "n", "robot", "pairs", "trlb_cost",
                "itrlb@1s", "itrlb@cap");
    for (const std::string& d : densities)
      for (const std::string& n : objects)
        for (tt::RobotType r : {tt::RobotType::kStationary, tt::RobotType::kMobile}) {
          std::vector<double> single, at1, atcap;
          for (int a = 0; a < pairs; ++a) {
            const std::string s = pairPath(data, d, n, a), g = pairPath(data, d, n, a + 1);
            if (!fs::exists(s) || !fs::exists(g)) continue;
            tt::TrlbImportDef def;
            def.robot = r;
            const tt::Instance inst = tt::importTrlbPair(s, g, def);
            rearrange::Rng rng1(rearrange::deriveSeed(seed, a)),
                rng2(rearrange::deriveSeed(seed, a));
            const tt::Plan p1 = registry.create("trlb", overrides)
                                    ->solve(inst, rearrange::Termination::timeLimit(cap), rng1);
            const tt::Plan p2 = registry.create("itrlb", overrides)
                                    ->solve(inst, rearrange::Termination::timeLimit(cap), rng2);
            if (p1.status != tt::SolveStatus::kSolved || p2.status != tt::SolveStatus::kSolved)
              continue;
            single.push_back(p1.cost.total);
            at1.push_back(bestAt(p2, 1.0) / p1.cost.total);
            atcap.push_back(p2.cost.total / p1.cost.total);
          }
          double mean_single = 0, mean1 = 0, meancap = 0;
          for (std::size_t k = 0; k < single.size(); ++k) {
            mean_single += single[k] / single.size();
            mean1 += at1[k] / single.size();
            meancap += atcap[k] / single.size();
          }
          std::printf("%-5s %-4s %-11s %6zu %12.4f %12.3f %12.3f\n", d.c_str(), n.c_str(),
                      tt::robotTypeName(r), single.size(), mean_single, mean1, meancap);
          std::fflush(stdout);
        }
    std::printf("# ratios: mean over pairs of itrlb best cost / trlb cost; peak memory %.1f MiB\n",
                peakMemoryMiB());
    return 0;
  }

  std::printf("%-5s %-4s %7s %10s %10s %10s %9s %8s %9s\n", "D", "n", "solved", "median_ms",
              "p95_ms", "worst_ms", "actions/n", "cost/lb", "peak_MiB");
  for (const std::string& d : densities)
    for (const std::string& n : objects) {
      std::vector<double> times, actions_per_n, ratio;
      int total = 0, solved = 0;
      for (int a = 0; a < pairs; ++a) {
        const std::string s = pairPath(data, d, n, a), g = pairPath(data, d, n, a + 1);
        if (!fs::exists(s) || !fs::exists(g)) continue;
        tt::TrlbImportDef def;
        def.robot = robot;
        const tt::Instance inst = tt::importTrlbPair(s, g, def);
        // on a shared machine one run's time is noisy; a pair's runs with one seed make one
        // plan, so the fastest of them measures it
        tt::Plan plan;
        double secs = std::numeric_limits<double>::infinity();
        for (int k = 0; k < repeat; ++k) {
          rearrange::Rng rng(rearrange::deriveSeed(seed, static_cast<std::uint64_t>(a)));
          auto planner = registry.create("trlb", overrides);
          const auto t0 = std::chrono::steady_clock::now();
          plan = planner->solve(inst, rearrange::Termination::timeLimit(cap), rng);
          secs = std::min(
              secs, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          if (plan.status != tt::SolveStatus::kSolved) break;  // the cap: once is enough
        }
        ++total;
        times.push_back(secs * 1e3);
        if (per_pair) {
          std::printf("  pair %d: %s %.3f ms, %zu actions", a, tt::solveStatusName(plan.status),
                      secs * 1e3, plan.actions.size());
          for (const auto& [name, value] : plan.stats.counters)
            std::printf(", %s %g", name.c_str(), value);
          std::printf("\n");
        }
        if (plan.status != tt::SolveStatus::kSolved) continue;
        // an independent re-check of every plan
        const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
        if (!v.valid) {
          std::printf("INVALID plan on %s -> %s: %s\n", s.c_str(), g.c_str(), v.reason.c_str());
          continue;
        }
        ++solved;
        actions_per_n.push_back(static_cast<double>(plan.actions.size()) /
                                static_cast<double>(inst.size()));
        ratio.push_back(plan.stats.lower_bound > 0 ? plan.cost.total / plan.stats.lower_bound
                                                   : 1.0);
      }
      if (total == 0) continue;
      double apn = 0, cr = 0;
      for (double x : actions_per_n) apn += x / actions_per_n.size();
      for (double x : ratio) cr += x / ratio.size();
      std::printf("%-5s %-4s %3d/%-3d %10.3f %10.3f %10.3f %9.3f %8.3f %9.1f\n", d.c_str(),
                  n.c_str(), solved, total, quantile(times, 0.5), quantile(times, 0.95),
                  *std::max_element(times.begin(), times.end()), apn, cr, peakMemoryMiB());
      std::fflush(stdout);
    }
  std::printf(
      "# times include unsolved runs (at the cap); actions/n and cost/lb over solved runs\n");
  return 0;
}
