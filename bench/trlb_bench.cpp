// TRLB on the public TRLB disk suite: ordered pairs (a, a+1) of each (D, n) folder, a time cap
// per instance, one row per (D, n): solved/total, median / p95 / worst planning time, actions
// per object, cost over lower bound, peak memory, the median instruction count per pair (where
// the machine counts them: perf_event_open, PERF_COUNT_HW_INSTRUCTIONS, user space) or else
// the planner's deterministic work counter, and, on the pairs the public Python TRLB was timed
// on (python-trlb-times.jsonl beside the data), its median time, ours on the same pairs, the
// ratio of the two medians and the actions per object of both. --per-pair prints each pair,
// with a fingerprint of its plan (equal before and after a speed change: the same plans).
// With --itrlb: Iterative TRLB's best cost after 1 s and after the cap, as a ratio to
// single-shot TRLB's, for both robots.
//
//   trlb_bench [--data DIR] [--densities 0.2,0.3] [--objects 10,20] [--pairs K] [--pair A] [--cap SEC]
//              [--robot stationary|mobile] [--seed S] [--itrlb] [--per-pair] [--repeat R]
//              [--python FILE] [--python-pairs] [--option NAME=VALUE]...
#include <linux/perf_event.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <tuple>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rearrange/common/json_reader.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/trlb_import.h"
#include "rearrange/tabletop/validator.h"

namespace tt = rearrange::tabletop;
namespace fs = std::filesystem;

namespace {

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

// User-space instructions of this thread, where the kernel and the machine allow counting them
// (virtual machines often expose no hardware counter: then `why` says so).
class InstructionCounter {
 public:
  InstructionCounter() {
    perf_event_attr attr{};
    attr.type = PERF_TYPE_HARDWARE;
    attr.size = sizeof attr;
    attr.config = PERF_COUNT_HW_INSTRUCTIONS;
    attr.disabled = 1;
    attr.exclude_kernel = 1;
    attr.exclude_hv = 1;
    fd_ = static_cast<int>(::syscall(SYS_perf_event_open, &attr, 0, -1, -1, 0));
    if (fd_ < 0) why_ = std::string("perf_event_open: ") + std::strerror(errno);
  }
  ~InstructionCounter() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool available() const { return fd_ >= 0; }
  const std::string& why() const { return why_; }
  void start() {
    if (fd_ < 0) return;
    ::ioctl(fd_, PERF_EVENT_IOC_RESET, 0);
    ::ioctl(fd_, PERF_EVENT_IOC_ENABLE, 0);
  }
  double stop() {
    if (fd_ < 0) return 0;
    ::ioctl(fd_, PERF_EVENT_IOC_DISABLE, 0);
    long long count = 0;
    if (::read(fd_, &count, sizeof count) != static_cast<ssize_t>(sizeof count)) return 0;
    return static_cast<double>(count);
  }

 private:
  int fd_ = -1;
  std::string why_;
};

// The planner's deterministic work: disk pairs of dependency graphs, children weighed by the
// primitive-plan searches, disk tests of buffer sampling, search states and tree nodes (-1
// where the planner reports none of them).
double workOf(const tt::Plan& plan) {
  double work = 0;
  bool any = false;
  for (const char* name : {"pair_tests", "search_children", "buffer_tests", "dfs_states", "tree_nodes"}) {
    const auto it = plan.stats.counters.find(name);
    if (it == plan.stats.counters.end()) continue;
    work += it->second;
    any = any || (std::string(name) != "dfs_states" && std::string(name) != "tree_nodes");
  }
  return any ? work : -1;
}

// The public Python TRLB's times, by (D in thousandths, n, start id): median of 3 [s], actions.
using PythonKey = std::tuple<long, int, int>;
struct PythonTime {
  double seconds = 0;
  int actions = 0;
};
long milli(double d) { return std::lround(d * 1000); }

std::map<PythonKey, PythonTime> readPythonTimes(const std::string& path) {
  std::map<PythonKey, PythonTime> out;
  std::ifstream in(path);
  if (!in) return out;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    const rearrange::Json j = rearrange::parseJson(line, path + ":" + std::to_string(line_no));
    for (const char* field : {"D", "n", "start_id", "goal_id", "python_trlb_s_median_of_3", "actions"})
      if (!j.contains(field) || !j[field].is_number()) {
        std::fprintf(stderr, "trlb_bench: %s:%d: field %s is missing or not a number\n", path.c_str(),
                     line_no, field);
        std::exit(2);
      }
    if (j["goal_id"].get<int>() != j["start_id"].get<int>() + 1) continue;  // pairs (a, a+1) only
    out[{milli(j["D"].get<double>()), j["n"].get<int>(), j["start_id"].get<int>()}] =
        PythonTime{j["python_trlb_s_median_of_3"].get<double>(), j["actions"].get<int>()};
  }
  return out;
}

double median(const std::vector<double>& v) { return quantile(v, 0.5); }

// FNV-1a over each action's object and pick and place coordinates (their bytes): equal
// fingerprints pair by pair mean the same plans, the check of a speed change
std::uint64_t fingerprint(const std::vector<tt::Action>& actions) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto mix = [&h](const void* data, std::size_t size) {
    const unsigned char* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 0x100000001b3ull;
  };
  for (const tt::Action& a : actions) {
    mix(&a.object, sizeof a.object);
    for (double x : {a.pick.x(), a.pick.y(), a.place.x(), a.place.y()}) mix(&x, sizeof x);
  }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = std::string(REARRANGE_SHARED_DATA) + "/trlb-disks";
  std::vector<std::string> densities = {"0.2", "0.3", "0.4", "0.5"};
  std::vector<std::string> objects = {"10", "20", "30", "40", "50", "60", "80", "100"};
  int pairs = 9;
  int only = -1;  // --pair A: the pair (A, A+1) alone (a profile of one pair)
  double cap = 10.0;
  std::uint64_t seed = 1;
  bool itrlb = false;
  bool per_pair = false;  // one line per pair too: time, actions and the planner's counters
  int repeat = 1;  // runs per pair, same seed (the same plan): the fastest is its time
  std::vector<std::string> overrides;  // planner options NAME=VALUE
  std::string python;                  // Python TRLB times (default: beside the data)
  bool python_pairs = false;           // only the pairs Python was timed on
  std::string robot_name = "stationary";
  CLI::App app{"trlb_bench: TRLB on the public disk suite against the public Python TRLB"};
  app.add_option("--data", data, "the suite's folder (trlb-disks)");
  app.add_option("--densities", densities, "densities, comma-separated (the suite's folder names)")
      ->delimiter(',');
  app.add_option("--objects", objects, "object counts, comma-separated")->delimiter(',');
  app.add_option("--pairs", pairs, "pairs per (density, n)")->check(CLI::Range(1, 1000000));
  app.add_option("--pair", only, "the pair (A, A+1) alone, a profile of one pair")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--cap", cap, "seconds per run")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "planner seed");
  app.add_option("--robot", robot_name, "stationary or mobile")
      ->check(CLI::IsMember({"stationary", "mobile"}));
  app.add_flag("--itrlb", itrlb, "Iterative TRLB instead of TRLB");
  app.add_flag("--per-pair", per_pair, "one line per pair too: time, actions, counters");
  app.add_option("--repeat", repeat, "runs per pair, same seed; the fastest is its time")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--option", overrides, "planner option NAME=VALUE (repeatable)");
  app.add_option("--python", python, "the Python TRLB's times (default: beside the data)");
  app.add_flag("--python-pairs", python_pairs, "only the pairs Python was timed on");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  const tt::RobotType robot = tt::parseRobotType(robot_name, "--robot");
  if (only >= 0) pairs = std::max(pairs, only + 1);
  if (!python.empty() && !fs::is_regular_file(python)) {
    std::fprintf(stderr, "trlb_bench: --python: %s is not a file\n", python.c_str());
    return 2;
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

  if (python.empty()) python = data + "/python-trlb-times.jsonl";
  const std::map<PythonKey, PythonTime> py = readPythonTimes(python);
  InstructionCounter counter;
  if (counter.available())
    std::printf("# instr: user-space instructions of the fastest run (perf_event_open)\n");
  else
    std::printf("# instr: not counted here (%s); work instead: the planner's deterministic work "
                "counter (dependency-graph disk pairs + search children weighed + buffer disk tests "
                "+ search states + tree nodes)\n",
                counter.why().c_str());
  if (py.empty())
    std::printf("# python: %s is absent or empty; no ratios\n", python.c_str());
  else
    std::printf("# python: %s (median of 3 per pair); py_ms and ours_ms are medians over the %s "
                "pairs it times, ratio = py_ms / ours_ms, act/n and py_act/n: actions per object of both there\n",
                python.c_str(), "same");
  const char* count_name = counter.available() ? "instr" : "work";
  std::printf("%-5s %-4s %7s %10s %10s %10s %9s %8s %9s %11s %6s %10s %10s %8s %9s %9s\n", "D", "n",
              "solved", "median_ms", "p95_ms", "worst_ms", "actions/n", "cost/lb", "peak_MiB",
              count_name, "pypairs", "py_ms", "ours_ms", "ratio", "act/n", "py_act/n");
  for (const std::string& d : densities)
    for (const std::string& n : objects) {
      std::vector<double> times, actions_per_n, ratio, counts, py_ms, ours_ms, py_apn, ours_apn;
      int total = 0, solved = 0;
      for (int a = 0; a < pairs; ++a) {
        if (only >= 0 && a != only) continue;
        const std::string s = pairPath(data, d, n, a), g = pairPath(data, d, n, a + 1);
        if (!fs::exists(s) || !fs::exists(g)) continue;
        const auto known = py.find({milli(std::atof(d.c_str())), std::atoi(n.c_str()), a});
        if (python_pairs && known == py.end()) continue;
        tt::TrlbImportDef def;
        def.robot = robot;
        const tt::Instance inst = tt::importTrlbPair(s, g, def);
        // on a shared machine one run's time is noisy; a pair's runs with one seed make one
        // plan, so the fastest of them measures it
        tt::Plan plan;
        double secs = std::numeric_limits<double>::infinity(), instructions = 0;
        for (int k = 0; k < repeat; ++k) {
          rearrange::Rng rng(rearrange::deriveSeed(seed, static_cast<std::uint64_t>(a)));
          auto planner = registry.create("trlb", overrides);
          counter.start();
          const auto t0 = std::chrono::steady_clock::now();
          plan = planner->solve(inst, rearrange::Termination::timeLimit(cap), rng);
          const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double ins = counter.stop();
          if (t < secs) {
            secs = t;
            instructions = ins;
          }
          if (plan.status != tt::SolveStatus::kSolved) break;  // the cap: once is enough
        }
        ++total;
        times.push_back(secs * 1e3);
        const double count = counter.available() ? instructions : workOf(plan);
        counts.push_back(count);
        const bool timed = known != py.end();
        if (timed && plan.status == tt::SolveStatus::kSolved) {
          py_ms.push_back(known->second.seconds * 1e3);
          ours_ms.push_back(secs * 1e3);
          py_apn.push_back(static_cast<double>(known->second.actions) / static_cast<double>(inst.size()));
          ours_apn.push_back(static_cast<double>(plan.actions.size()) / static_cast<double>(inst.size()));
        }
        if (per_pair) {
          std::printf("  pair %d: %s %.3f ms, %s %.0f, %zu actions, plan %016llx", a,
                      tt::solveStatusName(plan.status), secs * 1e3, count_name, std::max(count, 0.0),
                      plan.actions.size(), static_cast<unsigned long long>(fingerprint(plan.actions)));
          if (timed)
            std::printf(", python %.3f ms (%.0fx), %d actions", known->second.seconds * 1e3,
                        known->second.seconds / secs, known->second.actions);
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
      double apn = 0, cr = 0, papn = 0, oapn = 0;
      for (double x : actions_per_n) apn += x / actions_per_n.size();
      for (double x : ratio) cr += x / ratio.size();
      for (double x : py_apn) papn += x / py_apn.size();
      for (double x : ours_apn) oapn += x / ours_apn.size();
      std::printf("%-5s %-4s %3d/%-3d %10.3f %10.3f %10.3f %9.3f %8.3f %9.1f", d.c_str(), n.c_str(),
                  solved, total, quantile(times, 0.5), quantile(times, 0.95),
                  *std::max_element(times.begin(), times.end()), apn, cr, peakMemoryMiB());
      if (median(counts) < 0)
        std::printf(" %11s", "-");  // a planner without the work counters
      else
        std::printf(" %11.0f", median(counts));
      if (py_ms.empty())
        std::printf(" %6d %10s %10s %8s %9s %9s\n", 0, "-", "-", "-", "-", "-");
      else
        std::printf(" %6zu %10.3f %10.4f %7.1fx %9.3f %9.3f\n", py_ms.size(), median(py_ms),
                    median(ours_ms), median(py_ms) / median(ours_ms), oapn, papn);
      std::fflush(stdout);
    }
  std::printf(
      "# times include unsolved runs (at the cap); actions/n and cost/lb over solved runs; %s is "
      "the median over the pairs\n",
      count_name);
  return 0;
}
