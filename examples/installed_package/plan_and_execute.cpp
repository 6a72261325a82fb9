// Generate a tabletop instance, plan it with TRLB, re-check the plan with the independent
// validator and execute it in Bullet with the KR5: the testbed used as a C++ library.
#include <cstdio>

#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/validator.h"

int main() {
  namespace tt = rearrange::tabletop;
  tt::GeneratorDef def;
  def.objects = 6;
  def.density = 0.2;
  rearrange::Rng rng(7);
  const tt::Instance inst = tt::generateInstance(def, rng);
  auto planner = tt::tabletopPlanners().create("trlb", {});
  const tt::Plan plan = planner->solve(inst, rearrange::Termination::timeLimit(5), rng);
  const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
  const rearrange::sim::SimReport report = rearrange::sim::simulatePlan(inst, plan);
  std::printf("plan: %zu actions, cost %.6f, validator %s (cost %.6f); executed: %s, max error %.3f mm\n",
              plan.actions.size(), plan.cost.total, v.valid ? "valid" : v.reason.c_str(), v.cost.total,
              report.success ? "success" : "failure", report.max_goal_error_mm);
  return v.valid && report.success ? 0 : 1;
}
