#pragma once
// What both `plan` subcommands (tabletop and lattice) share: the planner list, and the checked
// limits, seed and output of a planning request, with Ctrl-C wired to the planner's stop flag.
#include <cstdint>
#include <atomic>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "rearrange/common/options.h"
#include "rearrange/common/registry.h"
#include "rearrange/common/termination.h"

namespace rearrange::cli {

// What a plan subcommand is given.
struct PlanArgs {
  std::string instance;
  std::string planner;
  std::string command;
  double time_limit = 10;
  std::optional<std::int64_t> iterations;
  std::uint64_t seed = 1;
  std::vector<std::string> options;  // NAME=VALUE, for the planner
  std::string out;
};

// The subcommand `plan` of `parent` (tabletop or lattice), running `action` on its arguments.
CLI::App& declarePlanCommand(Commands& cli, CLI::App& parent, const std::string& family,
                        std::function<int(const PlanArgs&)> action);

template <typename PlannerT>
void printPlannerList(const Registry<PlannerT>& registry) {
  for (const auto& e : registry.entries()) {
    std::cout << e.name << "  " << e.summary << "\n";
    for (const auto& o : e.options)
      std::cout << "    --option " << o.name << "=" << o.default_value << "  (" << optionTypeName(o.type) << ") "
                << o.help << (o.paper_value.empty() ? "" : " [profile=paper: " + o.paper_value + "]") << "\n";
  }
}

struct PlanRequest {
  std::string planner;
  std::string command;  // an external planner, run by /bin/sh -c, instead of `planner`
  std::string instance_path;
  std::string out_path;
  std::uint64_t seed = 1;
  Termination termination;  // time limit, optional iteration budget, Ctrl-C
  double time_limit_s = 10;
  std::optional<std::uint64_t> iterations;
  const std::atomic<bool>* stop = nullptr;  // set by Ctrl-C while an InterruptGuard lives
};

// Checks that one of --planner and --command is given, and INSTANCE; throws InputError naming the
// flag (UsageError without INSTANCE).
PlanRequest readPlanRequest(const PlanArgs& args);

// The plan commands' exit code: 0 solved, 1 no plan within the limit, and 130 when Ctrl-C
// stopped the planner before any plan. An interruption is said on stderr (the planner itself
// only reports that it stopped early, status timed_out).
int planExitCode(const std::string& planner, bool solved);

// While alive, Ctrl-C sets the stop flag of every request's termination instead of killing us.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

}  // namespace rearrange::cli
