#include "plan_request.h"

#include <atomic>
#include <csignal>
#include <iostream>

#include "rearrange/common/input_error.h"

namespace rearrange::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onInterrupt(int) { g_stop.store(true); }

}  // namespace

Args parsePlanArgs(const std::vector<std::string>& argv) {
  return Args(argv, {"--planner", "--command", "--time-limit", "--iterations", "--seed", "--option", "-o"},
              {}, {"--option"});
}

PlanRequest readPlanRequest(const Args& a, const std::string& usage) {
  a.requirePositional(1, 1, usage);
  PlanRequest r;
  r.planner = a.text("--planner", "");
  r.command = a.text("--command", "");
  if (!r.command.empty() && !r.planner.empty())
    throw InputError("--command: an external planner replaces --planner; give one of them");
  if (!r.command.empty() && a.has("--option"))
    throw InputError("--option: an external command takes its options in its own arguments");
  if (r.planner.empty() && r.command.empty())
    throw InputError("--planner: is required (--planner list shows them), or --command for an external planner");
  const double limit = a.number("--time-limit", 10.0);
  if (!(limit > 0)) throw InputError("--time-limit: must be positive, got " + a.text("--time-limit", ""));
  const std::int64_t iterations = a.integer("--iterations", -1);
  if (a.has("--iterations") && iterations < 1)
    throw InputError("--iterations: must be a positive integer, got " + a.text("--iterations", ""));
  r.seed = a.seed("--seed", 1);
  r.out_path = a.text("-o", "");
  r.instance_path = a.positional()[0];
  r.termination = Termination::timeLimit(limit).withStopFlag(&g_stop);
  r.time_limit_s = limit;
  if (iterations > 0) {
    r.iterations = static_cast<std::uint64_t>(iterations);
    r.termination = r.termination.withIterations(*r.iterations);
  }
  r.stop = &g_stop;
  return r;
}

int planExitCode(const std::string& planner, bool solved) {
  if (g_stop.load()) {
    std::cerr << planner << ": interrupted by Ctrl-C; "
              << (solved ? "the best plan so far is written" : "no plan yet") << "\n";
    if (!solved) return 130;
  }
  return solved ? 0 : 1;
}

InterruptGuard::InterruptGuard() { std::signal(SIGINT, onInterrupt); }
InterruptGuard::~InterruptGuard() { std::signal(SIGINT, SIG_DFL); }

}  // namespace rearrange::cli
