// Regression of executed goal accuracy: seeded generated instances (both robots, n = 5-15,
// D = 0.2-0.3) planned by TRLB and executed in Bullet must succeed with max goal error < 5 mm,
// median < 2 mm and no disturbed object; a second run gives a byte-identical report.
// 36 episodes, about 45 s on 2 cores in Release. Built with REARRANGE_SANITIZE it keeps two
// small instances per robot (about 16 s; Bullet itself is not instrumented).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rearrange/sim/executor.h"
#include "support/executed_accuracy.h"
#include "support/regression_scenes.h"

namespace rearrange::sim {
namespace {

namespace tt = rearrange::tabletop;

using Case = rearrange::regression::RegressionScene;

std::string caseName(const ::testing::TestParamInfo<Case>& info) { return info.param.name(); }

class ExecutedAccuracy : public ::testing::TestWithParam<Case> {};

TEST_P(ExecutedAccuracy, TrlbPlanExecutesWithinMillimetres) {
  const tt::Instance inst = GetParam().instance();
  const tt::Plan plan = GetParam().trlbPlan(inst);
  ASSERT_EQ(plan.status, tt::SolveStatus::kSolved);
  ASSERT_FALSE(plan.actions.empty());
  const SimReport r = simulatePlan(inst, plan);
  ASSERT_EQ(r.objects.size(), inst.disks().size());
  rearrange::testing::expectExecutedAccurately(r);
  ASSERT_EQ(r.actions.size(), plan.actions.size());
  for (const ActionResult& a : r.actions) EXPECT_TRUE(a.completed) << "action " << a.index;
  RecordProperty("max_goal_error_mm", std::to_string(r.max_goal_error_mm));
  RecordProperty("median_goal_error_mm", std::to_string(r.median_goal_error_mm));
  RecordProperty("sim_time_s", std::to_string(r.sim_time_s));
}

std::vector<Case> cases() {
#ifdef REARRANGE_SANITIZE_BUILD
  std::vector<Case> out;
  for (tt::RobotType robot : {tt::RobotType::kStationary, tt::RobotType::kMobile}) {
    out.push_back({robot, 5, 0.2, 1});
    out.push_back({robot, 10, 0.3, 2});
  }
  return out;
#else
  return rearrange::regression::regressionScenes();
#endif
}

INSTANTIATE_TEST_SUITE_P(Seeded, ExecutedAccuracy, ::testing::ValuesIn(cases()), caseName);

class Determinism : public ::testing::TestWithParam<tt::RobotType> {};

TEST_P(Determinism, SecondRunGivesAByteIdenticalReport) {
  const Case c{GetParam(), 10, 0.3, 7};
  const tt::Instance inst = c.instance();
  const tt::Plan plan = c.trlbPlan(inst);
  ASSERT_EQ(plan.status, tt::SolveStatus::kSolved);
  Json a = reportToJson(simulatePlan(inst, plan));
  Json b = reportToJson(simulatePlan(inst, plan));
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a.dump(), b.dump());
}

INSTANTIATE_TEST_SUITE_P(Robots, Determinism,
                         ::testing::Values(tt::RobotType::kStationary, tt::RobotType::kMobile),
                         [](const ::testing::TestParamInfo<tt::RobotType>& info) {
                           return std::string(tt::robotTypeName(info.param));
                         });

}  // namespace
}  // namespace rearrange::sim
