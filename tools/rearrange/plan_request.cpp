#include "plan_request.h"

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include "rearrange/common/input_error.h"

namespace rearrange::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onInterrupt(int) { g_stop.store(true); }

}  // namespace

CLI::App& declarePlanCommand(Commands& cli, CLI::App& parent, const std::string& family,
                        std::function<int(const PlanArgs&)> action) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App& c = cli.add(
      parent, "plan", "plan an instance with a planner of the " + family + " family, or an external one",
      "  --planner list prints the planners with their typed options (--option NAME=VALUE).\n"
      "  Exit 0 solved, 1 no plan within the limit, 2 bad input. Ctrl-C stops the planner and\n"
      "  keeps the best plan so far (exit 0), or exits 130 when it had none. --command runs an\n"
      "  external planner in any language through /bin/sh: the instance on its stdin,\n"
      "  REARRANGE_TIME_LIMIT, REARRANGE_SEED, REARRANGE_FAMILY (REARRANGE_ITERATIONS) in its\n"
      "  environment, one plan on its stdout, re-checked by the validator (exit 1 when invalid).",
      [a, action] { return action(*a); });
  positional(c, "INSTANCE", a->instance, "the instance file (not with --planner list)", true);
  option(c, "--planner", a->planner, "NAME", "the planner, or 'list' to list them");
  option(c, "--command", a->command, "\"PROGRAM ARGS...\"", "an external planner instead of --planner");
  option(c, "--time-limit", a->time_limit, "SEC", "stop after this many seconds of wall clock")
      ->check(positive());
  option(c, "--iterations", a->iterations, "N", "stop after N iterations")
      ->check(positiveInteger())
      ->default_str("none");
  option(c, "--seed", a->seed, "S", "the seed of the planner's randomness");
  option(c, "--option", a->options, "NAME=VALUE", "a typed option of the planner (repeatable)");
  option(c, "-o", a->out, "PLAN", "write the plan here (default: stdout)");
  return c;
}

PlanRequest readPlanRequest(const PlanArgs& a) {
  PlanRequest r;
  r.planner = a.planner;
  r.command = a.command;
  if (!r.command.empty() && !r.planner.empty())
    throw InputError("--command: an external planner replaces --planner; give one of them");
  if (!r.command.empty() && !a.options.empty())
    throw InputError("--option: an external command takes its options in its own arguments");
  if (r.planner.empty() && r.command.empty())
    throw InputError("--planner: is required (--planner list shows them), or --command for an external planner");
  if (a.instance.empty()) throw UsageError("INSTANCE is missing");
  r.seed = a.seed;
  r.out_path = a.out;
  r.instance_path = a.instance;
  r.termination = Termination::timeLimit(a.time_limit).withStopFlag(&g_stop);
  r.time_limit_s = a.time_limit;
  if (a.iterations) {
    r.iterations = static_cast<std::uint64_t>(*a.iterations);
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
