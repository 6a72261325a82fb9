#pragma once
// An external planner of a sweep (a spec's planner with "command"): per run, the command gets the
// instance JSON on standard input and REARRANGE_TIME_LIMIT, REARRANGE_SEED, REARRANGE_ITERATIONS
// (only with an iteration budget) and REARRANGE_FAMILY in its environment, starts in the spec's
// folder, and prints one plan in the published format on standard output. It is timed from
// outside and killed, with whatever it started, past twice its limit plus the spec's
// kill_grace_s (30 s by default).
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/bench/spec.h"

namespace rearrange::bench {

struct ExternalPlan {
  std::string failure;  // empty: `plan` holds the parsed output; else "error" or "killed"
  std::string message;  // why, with the end of its stderr
  Json plan;
  double seconds = 0;   // wall time of the command
};

// What one call of an external planner needs; `rearrange plan --command` fills it directly.
struct PlannerCommandDef {
  std::vector<std::string> argv;
  std::string family;  // "tabletop" or "lattice"
  std::string instance_text;
  double time_limit_s = 10;
  std::uint64_t seed = 1;
  std::optional<std::uint64_t> iterations;
  std::string working_directory;  // empty: ours
  double kill_grace_s = 30;
  const std::atomic<bool>* stop = nullptr;  // Ctrl-C
};
ExternalPlan runPlannerCommand(const PlannerCommandDef& def);

// The run's command on the run's instance, in the spec's folder.
ExternalPlan runExternalPlanner(const Spec& spec, const RunDef& run, const std::string& instance_text);

// How long the sweep waits for a run before it kills the run itself.
double runDeadlineSeconds(const Spec& spec, const RunDef& run);

}  // namespace rearrange::bench
