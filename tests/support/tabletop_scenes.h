#pragma once
// Small tabletop scenes shared by tests, written inline so each test shows its numbers.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::testing {

// A generated instance of n disks at this density, seeded.
inline tabletop::Instance randomInstance(int n, double density, tabletop::RobotType robot,
                                         std::uint64_t seed) {
  tabletop::GeneratorDef def;
  def.objects = n;
  def.density = density;
  def.robot = robot;
  Rng rng(seed);
  return tabletop::generateInstance(def, rng);
}

// A registered planner's plan, from a fresh planner with its own seeded generator.
inline tabletop::Plan runPlanner(const std::string& planner, const tabletop::Instance& inst,
                                 const Termination& t, std::uint64_t seed,
                                 const std::vector<std::string>& options = {}) {
  Rng rng(seed);
  return tabletop::tabletopPlanners().create(planner, options)->solve(inst, t, rng);
}

// Four disks on a 1 m table: 0 and 1 swap places (one must go to a buffer), 3 moves out of
// 2's goal before 2 moves. The same scene as scenes/swap4.json.
inline tabletop::Instance swapScene(tabletop::RobotType type = tabletop::RobotType::kStationary,
                                    double mc = 0.001) {
  tabletop::InstanceDef def;
  def.name = "swap4";
  def.table = {1.0, 1.0};
  def.robot = {type, {0.5, 0.0}};
  def.manipulation_cost = mc;
  def.disks = {{0, 0.06, {0.3, 0.5}, {0.7, 0.5}},
               {1, 0.06, {0.7, 0.5}, {0.3, 0.5}},
               {2, 0.06, {0.5, 0.2}, {0.5, 0.8}},
               {3, 0.06, {0.5, 0.8}, {0.2, 0.2}}};
  return tabletop::Instance::create(def);
}

// A plan of these actions, as a scripted planner would give it.
inline tabletop::Plan scriptedPlan(std::vector<tabletop::Action> actions) {
  tabletop::Plan p;
  p.planner = "scripted";
  p.actions = std::move(actions);
  return p;
}

// A valid plan for swapScene(): 1 to a buffer, 0 home, 1 home, 3 away, 2 home.
inline std::vector<tabletop::Action> swapScenePlan() {
  return {{1, {0.7, 0.5}, {0.8, 0.2}},
          {0, {0.3, 0.5}, {0.7, 0.5}},
          {1, {0.8, 0.2}, {0.3, 0.5}},
          {3, {0.5, 0.8}, {0.2, 0.2}},
          {2, {0.5, 0.2}, {0.5, 0.8}}};
}

}  // namespace rearrange::testing
