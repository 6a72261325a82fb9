#include "replan.h"

#include <exception>

#include "rearrange/common/termination.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::sim {

ReplanOutcome replanFromObserved(const tabletop::Instance& instance, const std::vector<tabletop::Vec2>& seen,
                                 const tabletop::Vec2& robot_at, const ClosedLoopDef& def) {
  ReplanOutcome out;
  try {
    tabletop::InstanceDef d = instance.definition();
    for (std::size_t i = 0; i < d.disks.size() && i < seen.size(); ++i) d.disks[i].start = seen[i];
    d.robot.start = robot_at;
    const tabletop::Instance observed = tabletop::Instance::create(d);
    const auto& entry = tabletop::tabletopPlanners().get(def.replan_planner);
    auto planner = entry.factory(PlannerOptions::fromText(entry.options, {}, entry.name));
    Rng rng(def.replan_seed);
    const Termination stop = Termination().withIterations(def.replan_iterations).withTimeLimit(def.replan_time_limit_s);
    tabletop::Plan plan = planner->solve(observed, stop, rng);
    out.status = solveStatusName(plan.status);
    out.planning_time_s = plan.stats.planning_time_s;
    if (plan.status == SolveStatus::kSolved) out.plan = std::move(plan);
  } catch (const std::exception& e) {
    out.status = std::string("error: ") + e.what();
  }
  return out;
}

}  // namespace rearrange::sim
