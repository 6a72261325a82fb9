#pragma once
// The seeded scenes of the executed-accuracy regression (issue 4): both robots, n = 5, 10, 15,
// D = 0.2, 0.3, seeds 1-3, planned by TRLB. Shared by the regression test and the image-check
// benchmark so both judge the same episodes.
#include <cstdint>
#include <string>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::regression {

struct RegressionScene {
  tabletop::RobotType robot;
  int objects;
  double density;
  std::uint64_t seed;

  std::string name() const {
    return std::string(tabletop::robotTypeName(robot)) + "_n" + std::to_string(objects) + "_D" +
           std::to_string(static_cast<int>(density * 100 + 0.5)) + "_seed" + std::to_string(seed);
  }

  tabletop::Instance instance() const {
    tabletop::GeneratorDef def;
    def.objects = objects;
    def.density = density;
    def.robot = robot;
    Rng rng(seed);
    return tabletop::generateInstance(def, rng);
  }

  // TRLB is one-shot: the time limit only guards against a hang, the plan does not depend on it
  tabletop::Plan trlbPlan(const tabletop::Instance& inst) const {
    auto planner = tabletop::tabletopPlanners().create("trlb", {});
    Rng rng(seed);
    return planner->solve(inst, Termination::timeLimit(60.0), rng);
  }
};

inline std::vector<RegressionScene> regressionScenes() {
  std::vector<RegressionScene> out;
  for (tabletop::RobotType robot : {tabletop::RobotType::kStationary, tabletop::RobotType::kMobile})
    for (int n : {5, 10, 15})
      for (double d : {0.2, 0.3})
        for (std::uint64_t seed : {1, 2, 3}) out.push_back({robot, n, d, seed});
  return out;
}

}  // namespace rearrange::regression
