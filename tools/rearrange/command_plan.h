#pragma once
// `rearrange plan INSTANCE --command "..."` (and `lattice plan`): an external planner in any
// language plans one instance under the same protocol as in a sweep (docs/results.md, "External
// planners"; the command line runs through /bin/sh -c), the validator re-checks its plan, and
// the plan goes to -o. Exit 0 for a valid plan, 1 when the command failed, gave no plan or an
// invalid one, 130 on Ctrl-C.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "rearrange/bench/external.h"
#include "commands.h"
#include "plan_request.h"
#include "rearrange/common/json_reader.h"
#include "rearrange/common/solve_result.h"

namespace rearrange::cli {

// The family's functions: instance text, plan from JSON, plan text, and the validator.
template <typename InstanceT, typename PlanT, typename Io>
int planWithCommand(const PlanRequest& req, const std::string& family, const InstanceT& inst,
                    const Io& io) {
  bench::PlannerCommandDef def;
  def.argv = {"/bin/sh", "-c", req.command};
  def.family = family;
  def.instance_text = io.instance_text(inst);
  def.time_limit_s = req.time_limit_s;
  def.seed = req.seed;
  def.iterations = req.iterations;
  def.stop = req.stop;
  bench::ExternalPlan ext;
  {
    const InterruptGuard ctrl_c;
    ext = bench::runPlannerCommand(def);
  }
  if (!ext.failure.empty()) {
    std::cerr << "command: " << ext.failure << ": " << ext.message << "\n";
    return planExitCode("command", false);
  }
  PlanT plan;
  try {
    plan = io.plan_from_json(ext.plan);
  } catch (const InputError& e) {
    std::cerr << "command: error: the command's plan: " << e.what() << "\n";
    return 1;
  }
  plan.stats.planning_time_s = ext.seconds;
  const auto v = io.validate(inst, plan);
  if (!ext.plan.contains("cost")) plan.cost = v.cost;
  const bool solved = plan.status == SolveStatus::kSolved;
  const bool cost_matches = std::abs(plan.cost.total - v.cost.total) <= 1e-6 * std::max(1.0, std::abs(v.cost.total));
  emit(io.plan_text(plan), req.out_path);
  std::cerr << "command: " << solveStatusName(plan.status) << ", "
            << (!solved ? "no plan" : !v.valid ? "INVALID: " + v.reason
                                    : !cost_matches ? "cost mismatch: the validator says " + Json(v.cost.total).dump()
                                                    : "valid, cost " + Json(v.cost.total).dump())
            << ", in " << ext.seconds << " s\n";
  return solved && v.valid && cost_matches ? 0 : 1;
}

}  // namespace rearrange::cli
