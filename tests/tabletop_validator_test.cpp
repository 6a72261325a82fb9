// The validator: one test per violation kind, valid plans with the formula's cost, and
// agreement with an independent replay written here on random instances and random plans.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/sampling.h"
#include "rearrange/tabletop/validator.h"
#include "support/tabletop_scenes.h"

namespace rearrange::tabletop {
namespace {

using testing::swapScene;
using testing::swapScenePlan;

TEST(ValidatorTest, AcceptsTheScriptedPlanWithTheFormulasCost) {
  for (RobotType type : {RobotType::kStationary, RobotType::kMobile}) {
    const Instance inst = swapScene(type);
    const ValidationResult v = validatePlan(inst, swapScenePlan());
    ASSERT_TRUE(v.valid) << v.reason;
    EXPECT_EQ(v.actions, 5u);
    EXPECT_EQ(v.violation, Violation::kNone);
    const PlanCost c = planCost(inst, swapScenePlan());
    EXPECT_EQ(v.cost.total, c.total);
    EXPECT_NEAR(v.cost.manipulation, 0.005, 1e-15);
  }
}

TEST(ValidatorTest, EmptyPlanIsValidOnlyWhenStartIsGoal) {
  EXPECT_EQ(validatePlan(swapScene(), {}).violation, Violation::kFinalNotGoal);
  InstanceDef def;
  def.disks = {{0, 0.1, {0.5, 0.5}, {0.5, 0.5}}};
  const ValidationResult v = validatePlan(Instance::create(def), {});
  EXPECT_TRUE(v.valid);
  EXPECT_EQ(v.cost.total, 0.0);
}

TEST(ValidatorTest, UnknownObject) {
  auto plan = swapScenePlan();
  plan[2].object = 42;
  const ValidationResult v = validatePlan(swapScene(), plan);
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.violation, Violation::kUnknownObject);
  EXPECT_EQ(v.action_index, 2);
  EXPECT_EQ(v.object_id, 42);
  EXPECT_NE(v.reason.find("action 2"), std::string::npos) << v.reason;
}

TEST(ValidatorTest, ObjectNotAtItsPickPoint) {
  auto plan = swapScenePlan();
  plan[1].pick = Vec2(0.31, 0.5);
  const ValidationResult v = validatePlan(swapScene(), plan);
  EXPECT_EQ(v.violation, Violation::kNotAtPick);
  EXPECT_EQ(v.action_index, 1);
  EXPECT_EQ(v.object_id, 0);
}

TEST(ValidatorTest, PlaceOffTheTable) {
  auto plan = swapScenePlan();
  plan[0].place = Vec2(0.97, 0.2);  // radius 0.06 sticks out past x = 1
  const ValidationResult v = validatePlan(swapScene(), plan);
  EXPECT_EQ(v.violation, Violation::kPlaceOffTable);
  EXPECT_EQ(v.action_index, 0);
}

TEST(ValidatorTest, PlaceOverlapsAnotherObject) {
  auto plan = swapScenePlan();
  plan.erase(plan.begin());  // 0 goes to 1's start while 1 is still there
  const ValidationResult v = validatePlan(swapScene(), plan);
  EXPECT_EQ(v.violation, Violation::kPlaceOverlaps);
  EXPECT_EQ(v.action_index, 0);
  EXPECT_EQ(v.object_id, 0);
  EXPECT_EQ(v.other_id, 1);
}

TEST(ValidatorTest, TouchingIsAllowed) {
  InstanceDef def;
  def.disks = {{0, 0.1, {0.2, 0.5}, {0.5, 0.5}}, {1, 0.1, {0.7, 0.5}, {0.7, 0.5}}};
  const Instance inst = Instance::create(def);
  // centre distance 0.2 = r0 + r1: touching
  EXPECT_TRUE(validatePlan(inst, {{0, {0.2, 0.5}, {0.5, 0.5}}}).valid);
  // 0.1 um closer than touching: overlap
  const ValidationResult v = validatePlan(inst, {{0, {0.2, 0.5}, {0.5 + 1e-7, 0.5}}});
  EXPECT_EQ(v.violation, Violation::kPlaceOverlaps);
}

TEST(ValidatorTest, FinalArrangementDiffersFromGoal) {
  auto plan = swapScenePlan();
  plan.pop_back();
  const ValidationResult v = validatePlan(swapScene(), plan);
  EXPECT_EQ(v.violation, Violation::kFinalNotGoal);
  EXPECT_EQ(v.action_index, -1);
  EXPECT_EQ(v.object_id, 2);
}

TEST(ValidatorTest, NonFiniteCoordinates) {
  auto plan = swapScenePlan();
  plan[3].place = Vec2(std::nan(""), 0.2);
  EXPECT_EQ(validatePlan(swapScene(), plan).violation, Violation::kNonFinite);
}

// --- stands and reach (issue 16) ----------------------------------------------------------

Instance mobileSwap(std::optional<double> reach) {
  InstanceDef def = swapScene(RobotType::kMobile).definition();
  def.robot.reach = reach;
  return Instance::create(def);
}

TEST(ValidatorTest, StandsMustLieOnTheBoundary) {
  auto plan = swapScenePlan();
  plan[2].place_stand = Vec2(0.3, 1e-7);  // within 1e-6 of y = 0: on it
  EXPECT_TRUE(validatePlan(mobileSwap(std::nullopt), plan).valid);
  plan[2].place_stand = Vec2(0.3, 0.01);
  const ValidationResult v = validatePlan(mobileSwap(std::nullopt), plan);
  EXPECT_EQ(v.violation, Violation::kStandOffBoundary);
  EXPECT_EQ(v.action_index, 2);
  EXPECT_NE(v.reason.find("action 2: place_stand [0.3, 0.01] is not on the table's boundary"), std::string::npos)
      << v.reason;
  plan[2].place_stand = Vec2(1.2, 0.5);  // outside the table
  EXPECT_EQ(validatePlan(mobileSwap(std::nullopt), plan).violation, Violation::kStandOffBoundary);
  plan[2].place_stand = Vec2(std::nan(""), 0);
  EXPECT_EQ(validatePlan(mobileSwap(std::nullopt), plan).violation, Violation::kNonFinite);
}

TEST(ValidatorTest, EveryLocationWithinReachOfItsStand) {
  // swap4's locations are at most 0.3 from the boundary: its closest points serve them all
  EXPECT_TRUE(validatePlan(mobileSwap(0.3), swapScenePlan()).valid);
  ValidationResult v = validatePlan(mobileSwap(0.29), swapScenePlan());
  EXPECT_EQ(v.violation, Violation::kOutOfReach);
  EXPECT_EQ(v.action_index, 0);  // the pick (0.7, 0.5) is 0.3 from x = 1
  EXPECT_NE(v.reason.find("action 0: pick [0.7, 0.5] is 0.3 from its stand (its closest boundary point)"),
            std::string::npos)
      << v.reason;
  // a stand farther away than the closest point
  auto plan = swapScenePlan();
  plan[3].place_stand = Vec2(0.0, 0.0);  // the place (0.2, 0.2) is sqrt(0.08) ~ 0.283 away
  EXPECT_TRUE(validatePlan(mobileSwap(0.3), plan).valid);
  plan[3].place_stand = Vec2(0.0, 0.5);  // sqrt(0.13) ~ 0.361 away
  v = validatePlan(mobileSwap(0.3), plan);
  EXPECT_EQ(v.violation, Violation::kOutOfReach);
  EXPECT_EQ(v.action_index, 3);
  EXPECT_NE(v.reason.find("place [0.2, 0.2] is 0.360555128 from its stand [0, 0.5]"), std::string::npos)
      << v.reason;
  // the stands count in the cost (the cost test checks planCost with stands by hand)
  plan[3].place_stand = Vec2(0.0, 0.0);
  const ValidationResult ok = validatePlan(mobileSwap(0.3), plan);
  ASSERT_TRUE(ok.valid) << ok.reason;
  EXPECT_EQ(ok.cost.total, planCost(mobileSwap(0.3), plan).total);
}

TEST(ValidatorTest, AStationaryArmHasNoStands) {
  auto plan = swapScenePlan();
  plan[4].pick_stand = Vec2(0.5, 0.0);
  const ValidationResult v = validatePlan(swapScene(), plan);
  EXPECT_EQ(v.violation, Violation::kStandOnStationary);
  EXPECT_EQ(v.action_index, 4);
}

// --- differential test against an independent replay ---------------------------------------

struct Replay {
  bool valid;
  int action;
  double cost;
};

// Perimeter coordinate of the boundary point closest to p (a point on the table or near it):
// the nearest side, ties in the order bottom, right, top, left.
double aroundTo(double W, double H, double x, double y) {
  x = std::min(std::max(x, 0.0), W);
  y = std::min(std::max(y, 0.0), H);
  const double away[4] = {y, W - x, H - y, x};
  const double along[4] = {x, W + y, W + H + (W - x), 2 * W + H + (H - y)};
  int side = 0;
  for (int k = 1; k < 4; ++k)
    if (away[k] < away[side]) side = k;
  return along[side];
}

// The stand of a location is fine: given only to a mobile base, within 1e-6 of the boundary,
// and (with a reach) the location within reach of it, or of its nearest boundary point.
bool standIsFine(const Instance& inst, const Vec2& at, const std::optional<Vec2>& stand) {
  const double W = inst.table().width, H = inst.table().height;
  const bool mobile = inst.robot().type == RobotType::kMobile;
  if (stand && !mobile) return false;
  double away = std::min({at.x(), W - at.x(), at.y(), H - at.y()});
  if (stand) {
    const double sx = stand->x(), sy = stand->y();
    const double off_x = std::max({-sx, 0.0, sx - W}), off_y = std::max({-sy, 0.0, sy - H});
    const double to_edge = off_x > 0 || off_y > 0 ? std::hypot(off_x, off_y)
                                                  : std::min({sx, W - sx, sy, H - sy});
    if (to_edge > 1e-6) return false;
    away = std::hypot(at.x() - sx, at.y() - sy);
  }
  return !inst.robot().reach || away <= *inst.robot().reach + 1e-6;
}

// Written from the problem statement alone: positions by id, plain loops, own cost code.
Replay independentReplay(const Instance& inst, const std::vector<Action>& plan) {
  const std::size_t n = inst.size();
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = inst.disk(i).start.x();
    y[i] = inst.disk(i).start.y();
  }
  const double W = inst.table().width, H = inst.table().height;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const Action& a = plan[k];
    int i = -1;
    for (std::size_t j = 0; j < n; ++j)
      if (inst.disk(j).id == a.object) i = static_cast<int>(j);
    if (i < 0) return {false, static_cast<int>(k), 0};
    if (std::hypot(x[i] - a.pick.x(), y[i] - a.pick.y()) > 1e-6) return {false, static_cast<int>(k), 0};
    if (!standIsFine(inst, a.pick, a.pick_stand)) return {false, static_cast<int>(k), 0};
    const double r = inst.disk(i).radius;
    if (a.place.x() < r - 1e-9 || a.place.x() > W - r + 1e-9 || a.place.y() < r - 1e-9 ||
        a.place.y() > H - r + 1e-9)
      return {false, static_cast<int>(k), 0};
    for (std::size_t j = 0; j < n; ++j)
      if (static_cast<int>(j) != i &&
          std::hypot(x[j] - a.place.x(), y[j] - a.place.y()) < r + inst.disk(j).radius - 1e-9)
        return {false, static_cast<int>(k), 0};
    if (!standIsFine(inst, a.place, a.place_stand)) return {false, static_cast<int>(k), 0};
    x[i] = a.place.x();
    y[i] = a.place.y();
  }
  for (std::size_t i = 0; i < n; ++i)
    if (std::hypot(x[i] - inst.disk(i).goal.x(), y[i] - inst.disk(i).goal.y()) > 1e-6) return {false, -1, 0};
  double travel = 0;
  if (inst.robot().type == RobotType::kStationary) {
    double px = inst.robot().start.x(), py = inst.robot().start.y();
    for (const Action& a : plan) {
      travel += std::hypot(a.pick.x() - px, a.pick.y() - py) + std::hypot(a.place.x() - a.pick.x(), a.place.y() - a.pick.y());
      px = a.place.x();
      py = a.place.y();
    }
  } else {
    // the base: around the perimeter, the shorter way, between stands (given or closest)
    const double W = inst.table().width, H = inst.table().height, P = 2 * (W + H);
    const auto to = [&](const Vec2& at, const std::optional<Vec2>& stand) {
      const Vec2& p = stand ? *stand : at;
      return aroundTo(W, H, p.x(), p.y());
    };
    double s = aroundTo(W, H, inst.robot().start.x(), inst.robot().start.y());
    for (const Action& a : plan)
      for (const double next : {to(a.pick, a.pick_stand), to(a.place, a.place_stand)}) {
        travel += std::min(std::fabs(next - s), P - std::fabs(next - s));
        s = next;
      }
  }
  return {true, -1, travel + inst.manipulationCost() * plan.size()};
}

// Random plans: a few moves to random free poses, then greedy passes that move every object
// whose goal is free home, then the rest home regardless; occasional deliberate faults
// (wrong pick point, unknown object).
// A mobile robot's actions get stands now and then: a boundary point near the location (within
// reach or not), rarely one just off the boundary.
std::optional<Vec2> randomStand(const Instance& inst, const Vec2& at, Rng& rng) {
  if (inst.robot().type != RobotType::kMobile || uniform01(rng) < 0.5) return std::nullopt;
  const double W = inst.table().width, H = inst.table().height;
  const double u = uniform01(rng), shift = 0.3 * (uniform01(rng) - 0.5);
  Vec2 s = uniform01(rng) < 0.5 ? Vec2(std::clamp(at.x() + shift, 0.0, W), u < 0.5 ? 0.0 : H)
                                : Vec2(u < 0.5 ? 0.0 : W, std::clamp(at.y() + shift, 0.0, H));
  if (uniform01(rng) < 0.02) s += Vec2(0.01, 0.01);
  return s;
}

std::vector<Action> randomPlan(const Instance& inst, Rng& rng) {
  const std::size_t n = inst.size();
  Arrangement at = inst.startArrangement();
  std::vector<Action> plan;
  const auto move = [&](std::size_t i, Vec2 place) {
    Action a{inst.disk(i).id, at[i], place};
    a.pick_stand = randomStand(inst, a.pick, rng);
    a.place_stand = randomStand(inst, a.place, rng);
    const double u = uniform01(rng);
    if (u < 0.01) a.pick += Vec2(0.01, 0);
    else if (u < 0.02) a.object = 1000;
    plan.push_back(a);
    at[i] = place;
  };
  const auto freeFor = [&](std::size_t i, const Vec2& p) {
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && disksCollide(p, inst.radius(i), at[j], inst.radius(j))) return false;
    return true;
  };
  const int wander = static_cast<int>(uniformIndex(rng, n + 1));
  for (int s = 0; s < wander; ++s) {
    const std::size_t i = uniformIndex(rng, n);
    std::vector<Circle> obs;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) obs.push_back({at[j], inst.radius(j)});
    if (auto p = sampleFreePose(inst.table(), inst.radius(i), obs, rng, 30)) move(i, *p);
  }
  for (std::size_t pass = 0; pass < n; ++pass)
    for (std::size_t i = 0; i < n; ++i)
      if (!samePose(at[i], inst.disk(i).goal) && freeFor(i, inst.disk(i).goal)) move(i, inst.disk(i).goal);
  for (std::size_t i = 0; i < n; ++i)
    if (!samePose(at[i], inst.disk(i).goal) && uniform01(rng) < 0.7) move(i, inst.disk(i).goal);
  return plan;
}

TEST(ValidatorTest, AgreesWithAnIndependentReplay) {
  int valid = 0, invalid = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    Rng rng(seed);
    GeneratorDef def;
    def.objects = 3 + static_cast<int>(seed % 8);
    def.density = 0.2;
    // a third stationary, a third mobile, a third mobile with a reach of 0.3 to 0.6
    def.robot = seed % 3 == 0 ? RobotType::kStationary : RobotType::kMobile;
    InstanceDef with = generateInstance(def, rng).definition();
    if (seed % 3 == 2) with.robot.reach = 0.3 + 0.3 * uniform01(rng);
    const Instance inst = Instance::create(with);
    const std::vector<Action> plan = randomPlan(inst, rng);
    const ValidationResult v = validatePlan(inst, plan);
    const Replay r = independentReplay(inst, plan);
    ASSERT_EQ(v.valid, r.valid) << "seed " << seed << ": " << v.reason;
    EXPECT_EQ(v.action_index, r.action) << "seed " << seed;
    if (v.valid) {
      EXPECT_NEAR(v.cost.total, r.cost, 1e-9);
      ++valid;
    } else {
      ++invalid;
    }
  }
  // both outcomes must be exercised for the comparison to mean anything
  EXPECT_GT(valid, 20);
  EXPECT_GT(invalid, 20);
}

}  // namespace
}  // namespace rearrange::tabletop
