// What every tabletop planner promises, checked over each registered planner: valid plans on
// seeded random instances of both robot types, the reported cost is the validator's, never
// below the lower bound, anytime traces never get worse, determinism for a seed, iteration
// budgets, the time limit within 50 ms, and a sensible status when no plan can be found; the
// same on mobile instances with robot.reach (their plans may carry stands). Every
// planner is checked in both profiles (profile=default and profile=paper, docs/planners.md).
//
// A new planner joins with two lines in kPlanners below, one per profile.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/validator.h"
#include "support/tabletop_scenes.h"

namespace rearrange::tabletop {
namespace {

using testing::randomInstance;

struct ConformanceEntry {
  const char* planner;
  // Iteration budget for the plan tests: the planner must find a plan within it on the random
  // instances here (n <= 14, D <= 0.4); a time limit of kSafetySeconds backs it up.
  std::uint64_t iterations;
  // Largest random instance the plan tests give it (exact searches may need small ones).
  int max_objects = 14;
  // Densest random instance it must solve (planners that are incomplete in dense scenes).
  double max_density = 0.4;
  // Proves the no-room swap infeasible (rather than timing out).
  bool proves_no_room = false;
  // The value of its `profile` option.
  const char* profile = "default";
};

// clang-format off
const ConformanceEntry kPlanners[] = {
    {"trlb", 2000, 14, 0.4, true},
    {"itrlb", 40, 14, 0.4, true},
    {"strap", 300, 12, 0.4, true},
    // ORLA* fixes each buffer pose over the whole interval the object sits there, so it is
    // incomplete where free space is fragmented: at D = 0.4 with n = 5 (r = 0.16 m) its search
    // space runs out on seed 1 (the paper runs it at D = 0.2 only)
    {"orla", 20000, 8, 0.3},
    {"mcts", 400, 10},
    // our own planner: STRAP itself without robot.reach (every instance above), its own search
    // with it (ValidPlansWithReach); profile=paper is the same planner
    {"mobile-reach", 300, 12, 0.4, true},
    // as their papers have them: TRLB without the repeated-move merge and the fewest-buffer
    // retries (in trlb and itrlb, and in the goal attempts of strap and orla); mcts without
    // progressive widening (one sampled buffer pose per object and node)
    {"trlb", 2000, 14, 0.4, true, "paper"},
    {"itrlb", 40, 14, 0.4, true, "paper"},
    {"strap", 300, 12, 0.4, true, "paper"},
    {"orla", 20000, 8, 0.3, false, "paper"},
    {"mcts", 400, 10, 0.4, false, "paper"},
    {"mobile-reach", 300, 12, 0.4, true, "paper"},
};
// clang-format on

constexpr double kSafetySeconds = 20.0;
constexpr double kTerminationSlack = 0.050;  // the promise: stop within 50 ms of the limit

std::string entryName(const ::testing::TestParamInfo<ConformanceEntry>& info) {
  const std::string profile = info.param.profile;
  std::string name = info.param.planner;
  std::replace(name.begin(), name.end(), '-', '_');  // test names take letters, digits and _
  return name + (profile == "default" ? "" : "_" + profile);
}

// The same instance with every radius shrunk by its own random factor in [0.6, 1]: still
// valid (shrinking never creates an overlap or leaves the table), now with mixed radii.
Instance mixedRadii(const Instance& inst, std::uint64_t seed) {
  InstanceDef def = inst.definition();
  Rng rng(seed);
  for (Disk& d : def.disks) d.radius *= uniformReal(rng, 0.6, 1.0);
  return Instance::create(def);
}

// Two disks that swap places on a table exactly as large as both side by side: each one's only
// pose is its own, so no buffer exists and the dependency is a cycle.
Instance noRoomSwap(RobotType robot) {
  InstanceDef def;
  def.name = "no-room swap";
  def.table = {1.0, 0.5};
  def.robot = {robot, {0.5, 0.0}};
  def.manipulation_cost = 0.001;
  def.disks = {{0, 0.25, {0.25, 0.25}, {0.75, 0.25}}, {1, 0.25, {0.75, 0.25}, {0.25, 0.25}}};
  return Instance::create(def);
}

// The same swap on a table 1.5 wide: solvable, but only by putting one disk exactly against
// the right wall, a pose of probability zero for a sampler; no proof of infeasibility holds.
Instance exactRoomSwap() {
  InstanceDef def = noRoomSwap(RobotType::kStationary).definition();
  def.name = "exact-room swap";
  def.table = {1.5, 0.5};
  return Instance::create(def);
}

const Instance& randomInstance40() {
  static const Instance inst = randomInstance(40, 0.4, RobotType::kMobile, 5);
  return inst;
}

// Plan JSON without the fields that measure time.
std::string timelessJson(const Plan& plan) {
  Json j = planToJson(plan);
  Json& stats = j["stats"];
  stats.erase("planning_time_s");
  stats.erase("time_to_first_s");
  stats.erase("time_to_best_s");
  for (Json& point : stats["trace"]) point[0] = 0;
  return j.dump();
}

class PlannerConformance : public ::testing::TestWithParam<ConformanceEntry> {
 protected:
  std::unique_ptr<Planner> make() const {
    return tabletopPlanners().create(GetParam().planner,
                                     {std::string("profile=") + GetParam().profile});
  }

  Plan solve(const Instance& inst, const Termination& term, std::uint64_t seed) const {
    Rng rng(seed);
    return make()->solve(inst, term, rng);
  }

  Termination planBudget() const {
    return Termination::iterations(GetParam().iterations).withTimeLimit(kSafetySeconds);
  }

  // Everything a solved plan must satisfy.
  void expectSound(const Instance& inst, const Plan& plan, const std::string& what) const {
    SCOPED_TRACE(what);
    ASSERT_EQ(plan.status, SolveStatus::kSolved) << plan.stats.message;
    EXPECT_EQ(plan.planner, GetParam().planner);
    EXPECT_EQ(plan.stats.profile, GetParam().profile);
    const ValidationResult v = validatePlan(inst, plan.actions);
    ASSERT_TRUE(v.valid) << v.reason;
    const double tol = 1e-9 * (1.0 + v.cost.total);
    EXPECT_NEAR(plan.cost.total, v.cost.total, tol);
    EXPECT_NEAR(plan.cost.travel, v.cost.travel, tol);
    EXPECT_NEAR(plan.cost.manipulation, v.cost.manipulation, tol);
    EXPECT_NEAR(plan.stats.lower_bound, lowerBound(inst), 1e-12 * (1.0 + plan.stats.lower_bound));
    EXPECT_GE(plan.cost.total, plan.stats.lower_bound * (1 - 1e-12));
    EXPECT_EQ(plan.stats.counters.count("rejected_invalid_plans"), 0u)
        << "the planner offered an invalid plan";
    // anytime: the trace only improves and ends at the reported plan
    ASSERT_FALSE(plan.stats.trace.empty());
    for (std::size_t k = 1; k < plan.stats.trace.size(); ++k) {
      EXPECT_LT(plan.stats.trace[k].cost, plan.stats.trace[k - 1].cost);
      EXPECT_GE(plan.stats.trace[k].seconds, plan.stats.trace[k - 1].seconds);
      EXPECT_GE(plan.stats.trace[k].iteration, plan.stats.trace[k - 1].iteration);
    }
    EXPECT_DOUBLE_EQ(plan.stats.trace.back().cost, plan.cost.total);
    EXPECT_GE(plan.stats.time_to_first_s, 0);
    EXPECT_LE(plan.stats.time_to_first_s, plan.stats.time_to_best_s);
    EXPECT_LE(plan.stats.time_to_best_s, plan.stats.planning_time_s);
  }
};

TEST_P(PlannerConformance, ValidPlansOnRandomInstancesOfBothRobots) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (double density : {0.2, 0.3, 0.4})
      for (int n : {5, GetParam().max_objects}) {
        if (density > GetParam().max_density + 1e-9) continue;
        for (std::uint64_t seed : {1u, 2u}) {
          const Instance inst = randomInstance(n, density, robot, seed);
          const Plan plan = solve(inst, planBudget(), seed);
          expectSound(inst, plan,
                      std::string(robotTypeName(robot)) + " D=" + std::to_string(density) +
                          " n=" + std::to_string(n) + " seed=" + std::to_string(seed));
          EXPECT_LE(plan.stats.iterations, GetParam().iterations);
        }
      }
}

TEST_P(PlannerConformance, ValidPlansWithMixedRadii) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (std::uint64_t seed : {3u, 4u, 5u}) {
      const Instance inst =
          mixedRadii(randomInstance(GetParam().max_objects, 0.4, robot, seed), seed);
      expectSound(inst, solve(inst, planBudget(), seed),
                  "mixed radii seed=" + std::to_string(seed));
    }
}

TEST_P(PlannerConformance, SameSeedGivesTheSamePlan) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    const Instance inst = randomInstance(std::min(12, GetParam().max_objects), 0.35, robot, 7);
    const Plan a = solve(inst, planBudget(), 42);
    const Plan b = solve(inst, planBudget(), 42);
    ASSERT_EQ(a.status, SolveStatus::kSolved);
    EXPECT_EQ(timelessJson(a), timelessJson(b));
  }
}

// Mobile instances with robot.reach 0.6 on a 2 x 1 table (every location within reach of its
// closest boundary point, so the closest-point plans of every planner are valid too). The
// instance's lower_bound is the closest-point model's, which a plan with stands may beat: the
// bound checked here is MC per object away from its goal.
Instance reachInstance(int n, double density, std::uint64_t seed) {
  GeneratorDef def;
  def.objects = n;
  def.density = density;
  def.robot = RobotType::kMobile;
  def.table = {2.0, 1.0};
  def.robot_start = Vec2(1.0, 0.0);
  def.reach = 0.6;
  Rng rng(seed);
  return generateInstance(def, rng);
}

TEST_P(PlannerConformance, ValidPlansWithReach) {
  for (int n : {5, 7})
    for (double density : {0.2, 0.3}) {
      const std::uint64_t seed = static_cast<std::uint64_t>(n) * 10 + (density > 0.25 ? 1 : 0);
      const Instance inst = reachInstance(n, density, seed);
      const Plan plan = solve(inst, planBudget(), seed);
      SCOPED_TRACE("reach 0.6 n=" + std::to_string(n) + " D=" + std::to_string(density));
      ASSERT_EQ(plan.status, SolveStatus::kSolved) << plan.stats.message;
      const ValidationResult v = validatePlan(inst, plan.actions);
      ASSERT_TRUE(v.valid) << v.reason;
      EXPECT_NEAR(plan.cost.total, v.cost.total, 1e-9 * (1.0 + v.cost.total));
      EXPECT_NEAR(plan.cost.travel, v.cost.travel, 1e-9 * (1.0 + v.cost.total));
      // the reach-aware lower bound holds (and is at least one manipulation per object)
      EXPECT_GE(lowerBound(inst), inst.manipulationCost() * n * (1 - 1e-12));
      EXPECT_GE(plan.cost.total, lowerBound(inst) * (1 - 1e-12));
      EXPECT_EQ(plan.stats.counters.count("rejected_invalid_plans"), 0u);
      ASSERT_FALSE(plan.stats.trace.empty());
      EXPECT_DOUBLE_EQ(plan.stats.trace.back().cost, plan.cost.total);
      EXPECT_LE(plan.stats.iterations, GetParam().iterations);
    }
}

TEST_P(PlannerConformance, SameSeedGivesTheSamePlanWithReach) {
  const Instance inst = reachInstance(7, 0.3, 17);
  const Plan a = solve(inst, planBudget(), 9);
  const Plan b = solve(inst, planBudget(), 9);
  ASSERT_EQ(a.status, SolveStatus::kSolved);
  EXPECT_EQ(timelessJson(a), timelessJson(b));
}

TEST_P(PlannerConformance, HonoursTheTimeLimitWithReach) {
  static const Instance inst = reachInstance(40, 0.3, 5);
  Plan plan;
  double wall = 0;
  for (int attempt = 0; attempt < 2; ++attempt) {  // once more on a busy machine, as above
    const auto t0 = std::chrono::steady_clock::now();
    plan = solve(inst, Termination::timeLimit(0.2), 1);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall <= 0.2 + kTerminationSlack) break;
  }
  EXPECT_LE(wall, 0.2 + kTerminationSlack);
  EXPECT_LE(plan.stats.planning_time_s, 0.2 + kTerminationSlack);
  if (plan.status == SolveStatus::kSolved) EXPECT_TRUE(validatePlan(inst, plan.actions).valid);
  else EXPECT_EQ(plan.status, SolveStatus::kTimedOut);
}

TEST_P(PlannerConformance, HonoursAnIterationBudget) {
  const Instance inst = randomInstance(GetParam().max_objects, 0.4, RobotType::kStationary, 11);
  for (std::uint64_t budget : {1u, 2u, 5u}) {
    const Plan plan = solve(inst, Termination::iterations(budget).withTimeLimit(kSafetySeconds), 3);
    EXPECT_LE(plan.stats.iterations, budget);
    if (plan.status == SolveStatus::kSolved) {
      EXPECT_TRUE(validatePlan(inst, plan.actions).valid);
    } else {
      EXPECT_EQ(plan.status, SolveStatus::kTimedOut);
      EXPECT_TRUE(plan.actions.empty());
    }
  }
}

TEST_P(PlannerConformance, HonoursTheTimeLimitWithin50ms) {
  // an instance whose only plans place a disk exactly against a wall keeps every sampling
  // planner busy until the limit (the no-room swap may be proven infeasible at once)
  for (double limit : {0.05, 0.2}) {
    const Instance inst = exactRoomSwap();
    const auto t0 = std::chrono::steady_clock::now();
    const Plan plan = solve(inst, Termination::timeLimit(limit), 1);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LE(wall, limit + kTerminationSlack);
    EXPECT_LE(plan.stats.planning_time_s, limit + kTerminationSlack);
  }
  // and an anytime planner on a solvable 40-object instance stops at the limit too, as does
  // every planner on the largest instance that keeps the suite short: 5000 objects (O(n^2)
  // set-up and components of thousands of objects; 20000 was measured from the command line)
#ifdef REARRANGE_SANITIZE_BUILD
  // the sanitizers make the O(n^2) set-up of 5000 objects several times slower (0.27 s against
  // 0.25 s in CI): only optimised builds hold the large instance to the 50 ms
  const std::vector<const Instance*> instances = {&randomInstance40()};
#else
  static const Instance large = randomInstance(5000, 0.4, RobotType::kStationary, 3);
  const std::vector<const Instance*> instances = {&randomInstance40(), &large};
#endif
  for (const Instance* inst : instances) {
    SCOPED_TRACE(std::to_string(inst->size()) + " objects");
    // the machine is shared: a run over the slack is repeated once (a planner that really
    // overshoots does so twice)
    Plan plan;
    double wall = 0;
    for (int attempt = 0; attempt < 2; ++attempt) {
      const auto t0 = std::chrono::steady_clock::now();
      plan = solve(*inst, Termination::timeLimit(0.2), 1);
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (wall <= 0.2 + kTerminationSlack) break;
    }
    EXPECT_LE(wall, 0.2 + kTerminationSlack);
    EXPECT_LE(plan.stats.planning_time_s, 0.2 + kTerminationSlack);
    if (plan.status == SolveStatus::kSolved) {
      EXPECT_TRUE(validatePlan(*inst, plan.actions).valid);
    } else {
      EXPECT_EQ(plan.status, SolveStatus::kTimedOut);
    }
  }
}

TEST_P(PlannerConformance, StopsWhenTheStopFlagIsSet) {
  std::atomic<bool> stop{true};
  const Instance inst = noRoomSwap(RobotType::kMobile);
  const auto t0 = std::chrono::steady_clock::now();
  const Plan plan = solve(inst, Termination().withStopFlag(&stop), 1);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LE(wall, kTerminationSlack);
  EXPECT_NE(plan.status, SolveStatus::kSolved);
}

TEST_P(PlannerConformance, NoRoomForABufferAndACycleEndsSensibly) {
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    const Instance inst = noRoomSwap(robot);
    for (const Termination& term : {Termination::timeLimit(0.1),
                                    Termination::iterations(200).withTimeLimit(kSafetySeconds)}) {
      const Plan plan = solve(inst, term, 5);
      EXPECT_TRUE(plan.status == SolveStatus::kInfeasible || plan.status == SolveStatus::kTimedOut)
          << solveStatusName(plan.status);
      if (GetParam().proves_no_room) {
        EXPECT_EQ(plan.status, SolveStatus::kInfeasible) << plan.stats.message;
      }
      EXPECT_TRUE(plan.actions.empty());
      EXPECT_FALSE(plan.stats.message.empty());
      EXPECT_EQ(plan.cost.total, 0);
    }
  }
}

TEST_P(PlannerConformance, AnInstanceAlreadyAtItsGoalNeedsNoAction) {
  InstanceDef def;
  def.table = {1.0, 1.0};
  def.disks = {{4, 0.1, {0.2, 0.2}, {0.2, 0.2}}, {9, 0.05, {0.7, 0.6}, {0.7, 0.6}}};
  const Instance inst = Instance::create(def);
  const Plan plan = solve(inst, planBudget(), 1);
  EXPECT_EQ(plan.status, SolveStatus::kSolved);
  EXPECT_TRUE(plan.actions.empty());
  EXPECT_EQ(plan.cost.total, 0);
}

INSTANTIATE_TEST_SUITE_P(Registered, PlannerConformance, ::testing::ValuesIn(kPlanners), entryName);

TEST(PlannerConformanceList, EveryRegisteredPlannerIsCheckedInBothProfiles) {
  for (const std::string& name : tabletopPlanners().names())
    for (const std::string profile : {"default", "paper"}) {
      const bool listed =
          std::any_of(std::begin(kPlanners), std::end(kPlanners), [&](const ConformanceEntry& e) {
            return name == e.planner && profile == e.profile;
          });
      EXPECT_TRUE(listed) << "add {\"" << name << "\", ITERATIONS, MAX_OBJECTS, ...} with profile "
                          << profile << " to kPlanners in " << __FILE__;
    }
}

TEST(PlannerConformanceList, AnUnknownProfileIsAnInputErrorNamingIt) {
  for (const std::string& name : tabletopPlanners().names()) {
    try {
      tabletopPlanners().create(name, {"profile=papers"});
      ADD_FAILURE() << name << " took profile=papers";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--option profile: must be paper or default"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace rearrange::tabletop
