// mobile-reach (issue 16 item 4): STRAP itself without robot.reach and for the stationary robot;
// with reach, its exhaustive search agrees with a brute force over action orders and optimal
// stands, several actions share a stand, plans beat STRAP's closest-point plans, a whole table in
// reach costs no travel, an unreachable goal is infeasible with a message naming it, and its
// options and command line. The shared promises are in tabletop_conformance_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/common/rng.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/mobile_reach.h"
#include "rearrange/tabletop/stands.h"
#include "rearrange/tabletop/strap.h"
#include "rearrange/tabletop/validator.h"
#include "support/cli_runner.h"

namespace rearrange::tabletop {
namespace {

Instance generated(int n, double density, RobotType robot, std::optional<double> reach,
                   std::uint64_t seed, Table table = {2.0, 1.0}) {
  GeneratorDef def;
  def.objects = n;
  def.density = density;
  def.robot = robot;
  def.table = table;
  def.robot_start = Vec2(table.width / 2, 0.0);
  def.reach = reach;
  Rng rng(seed);
  return generateInstance(def, rng);
}

Plan plan(Planner& planner, const Instance& inst, std::uint64_t iterations, std::uint64_t seed) {
  Rng rng(seed);
  return planner.solve(inst, Termination::iterations(iterations).withTimeLimit(20), rng);
}

// plan JSON without the fields that measure time and without the profile's name
std::string timelessAnyProfile(const Plan& p) {
  Json j = planToJson(p);
  for (const char* key : {"planning_time_s", "time_to_first_s", "time_to_best_s", "profile"})
    j["stats"].erase(key);
  for (Json& point : j["stats"]["trace"]) point[0] = 0;
  return j.dump();
}

TEST(MobileReachTest, WithoutReachItIsStrap) {
  const auto mine = tabletopPlanners().create("mobile-reach", {});
  const auto strap = tabletopPlanners().create("strap", {});
  for (RobotType robot : {RobotType::kMobile, RobotType::kStationary})
    for (std::uint64_t seed : {1u, 2u}) {
      const Instance inst = generated(7, 0.3, robot, std::nullopt, seed, {1.0, 1.0});
      const Plan a = plan(*mine, inst, 60, seed), b = plan(*strap, inst, 60, seed);
      ASSERT_EQ(a.status, SolveStatus::kSolved) << a.stats.message;
      EXPECT_EQ(a.planner, "mobile-reach");
      EXPECT_EQ(a.cost.total, b.cost.total);
      EXPECT_EQ(a.stats.iterations, b.stats.iterations);
      EXPECT_EQ(a.stats.counters.at("closest_point_model"), 1);
      ASSERT_EQ(a.actions.size(), b.actions.size());
      for (std::size_t i = 0; i < a.actions.size(); ++i) {
        EXPECT_EQ(a.actions[i].object, b.actions[i].object);
        EXPECT_EQ(a.actions[i].place, b.actions[i].place);
        EXPECT_FALSE(a.actions[i].pick_stand || a.actions[i].place_stand);
      }
    }
}

// n disks of radius 0.05 whose starts and goals are distinct cells of a 0.2 grid on the 2 x 1
// table: no goal is ever blocked, so the plans worth having move each object once, and the
// cheapest is the cheapest order with its optimal stands.
Instance freeGoals(int n, double reach, std::uint64_t seed) {
  std::vector<Vec2> cells;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 5; ++j) cells.emplace_back(0.1 + 0.2 * i, 0.1 + 0.2 * j);
  Rng rng(seed);
  shuffle(cells, rng);
  InstanceDef def;
  def.table = {2.0, 1.0};
  def.robot = Robot{RobotType::kMobile, {1.0, 0.0}, reach};
  def.manipulation_cost = 0.001;
  for (int k = 0; k < n; ++k) def.disks.push_back({k, 0.05, cells[2 * k], cells[2 * k + 1]});
  return Instance::create(def);
}

double bruteForce(const Instance& inst) {
  std::vector<int> order(inst.size());
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<Action> actions;
    for (int k : order)
      actions.emplace_back(inst.disk(k).id, inst.disk(k).start, inst.disk(k).goal);
    const StandsResult r = optimizeStands(inst, actions);
    if (r.feasible) best = std::min(best, r.cost.total);
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

TEST(MobileReachTest, ExhaustiveSearchMatchesABruteForceOverOrdersAndStands) {
  MobileReachParams p;
  p.strap.goal_attempt = false;  // the search alone, run until its open list is empty
  p.strap.refine = false;
  const auto planner = makeMobileReachPlanner(p);
  for (std::uint64_t seed : {1u, 2u, 3u})
    for (double reach : {0.5, 0.8}) {
      const Instance inst = freeGoals(5, reach, seed);
      const Plan found = plan(*planner, inst, 1000000, seed);
      SCOPED_TRACE("seed " + std::to_string(seed) + " reach " + std::to_string(reach));
      ASSERT_EQ(found.status, SolveStatus::kSolved);
      EXPECT_LT(found.stats.iterations, 1000000u);  // finished, not stopped
      EXPECT_GT(found.stats.counters.at("expanded"), 5);
      EXPECT_TRUE(validatePlan(inst, found.actions).valid);
      EXPECT_NEAR(found.cost.total, bruteForce(inst), 1e-9);
    }
}

TEST(MobileReachTest, SeveralActionsPerStandAndCheaperThanStrapsClosestPointPlans) {
  const auto mine = tabletopPlanners().create("mobile-reach", {});
  const auto strap = tabletopPlanners().create("strap", {});
  for (std::uint64_t seed : {4u, 5u, 6u}) {
    const Instance inst = generated(7, 0.3, RobotType::kMobile, 0.6, seed);
    const Plan a = plan(*mine, inst, 100, seed), b = plan(*strap, inst, 100, seed);
    ASSERT_EQ(a.status, SolveStatus::kSolved) << a.stats.message;
    ASSERT_EQ(b.status, SolveStatus::kSolved) << b.stats.message;
    EXPECT_TRUE(validatePlan(inst, a.actions).valid);
    EXPECT_LT(a.cost.total, b.cost.total) << "seed " << seed;
    // consecutive operations from one stand: the base does not move between them
    int shared = 0;
    std::optional<Vec2> at;
    for (const Action& act : a.actions) {
      ASSERT_TRUE(act.pick_stand && act.place_stand);
      shared += (at && (*at - *act.pick_stand).norm() < 1e-12) +
                ((*act.pick_stand - *act.place_stand).norm() < 1e-12);
      at = act.place_stand;
    }
    EXPECT_GT(shared, 0) << "seed " << seed;
  }
}

TEST(MobileReachTest, AWholeTableInReachCostsNoTravel) {
  // reach 2.3 beyond the 2 x 1 table's diagonal: the base never leaves its start
  const Instance inst = generated(6, 0.3, RobotType::kMobile, 2.3, 8);
  const Plan p = plan(*tabletopPlanners().create("mobile-reach", {}), inst, 50, 8);
  ASSERT_EQ(p.status, SolveStatus::kSolved);
  EXPECT_EQ(p.cost.travel, 0.0);
  EXPECT_NEAR(p.cost.total, inst.manipulationCost() * static_cast<double>(p.actions.size()), 1e-15);
  EXPECT_TRUE(validatePlan(inst, p.actions).valid);
}

TEST(MobileReachTest, AGoalOutOfReachOfTheWholeBoundaryIsInfeasible) {
  InstanceDef def;
  def.table = {2.0, 1.0};
  def.robot = Robot{RobotType::kMobile, {1.0, 0.0}, 0.3};
  def.manipulation_cost = 0.001;
  def.disks = {{3, 0.05, {0.1, 0.1}, {1.0, 0.5}}};  // the centre: 0.5 from every side
  const Plan p =
      plan(*tabletopPlanners().create("mobile-reach", {}), Instance::create(def), 100, 1);
  EXPECT_EQ(p.status, SolveStatus::kInfeasible);
  EXPECT_TRUE(p.actions.empty());
  EXPECT_NE(p.stats.message.find("object 3: its goal [1, 0.5] is farther than robot.reach 0.3"),
            std::string::npos)
      << p.stats.message;
}

TEST(MobileReachTest, OptionsAndProfiles) {
  const auto& entry = tabletopPlanners();
  const Instance inst = generated(6, 0.3, RobotType::kMobile, 0.6, 9);
  // STRAP's options and the share of reachable buffers; paper == default (our own planner)
  for (const char* option :
       {"goal_attempt_iterations", "buffer_samples", "refine_time_s", "reachable_buffer_share"})
    EXPECT_NO_THROW(entry.create("mobile-reach", {std::string(option) + "=1"})) << option;
  const Plan paper = plan(*entry.create("mobile-reach", {"profile=paper"}), inst, 40, 3);
  const Plan deflt = plan(*entry.create("mobile-reach", {"profile=default"}), inst, 40, 3);
  ASSERT_EQ(paper.status, SolveStatus::kSolved);
  EXPECT_EQ(paper.stats.profile, "paper");
  EXPECT_EQ(timelessAnyProfile(paper), timelessAnyProfile(deflt));
  for (const auto& [text, needle] :
       {std::pair("reachable_buffer_share=1.5",
                  "--option reachable_buffer_share: must be in [0, 1]"),
        std::pair("duplicate_tolerance=0", "--option duplicate_tolerance: must be in (0, 1)"),
        std::pair("goal_attempt_iterations=0",
                  "--option goal_attempt_iterations: must be in [1,")}) {
    try {
      entry.create("mobile-reach", {text});
      ADD_FAILURE() << text << " was taken";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  // a different share of reachable buffers is a different search, still valid
  const Plan uniform =
      plan(*entry.create("mobile-reach", {"reachable_buffer_share=0"}), inst, 40, 3);
  ASSERT_EQ(uniform.status, SolveStatus::kSolved);
  EXPECT_TRUE(validatePlan(inst, uniform.actions).valid);
}

TEST(MobileReachTest, FromTheCommandLine) {
  using rearrange::testing::runCli;
  rearrange::testing::ScratchDir dir;
  const std::string inst = dir.file("i.json"), out = dir.file("p.json");
  ASSERT_EQ(runCli("generate --objects 6 --density 0.25 --robot mobile --table 2,1 --reach 0.6 "
                   "--seed 3 -o " +
                   inst)
                .exit_code,
            0);
  const auto solved =
      runCli("plan " + inst + " --planner mobile-reach --iterations 30 --seed 2 -o " + out);
  ASSERT_EQ(solved.exit_code, 0) << solved.err;
  const auto checked = runCli("validate " + inst + " " + out);
  EXPECT_EQ(checked.exit_code, 0) << checked.out;
  EXPECT_NE(rearrange::testing::readText(out).find("pick_stand"), std::string::npos);
  const auto bad =
      runCli("plan " + inst + " --planner mobile-reach --option reachable_buffer_share=2 -o " +
             dir.file("q.json"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("reachable_buffer_share"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("q.json")));
}

}  // namespace
}  // namespace rearrange::tabletop
