// Faults (issue 9): every planner stops within its limit on adversarial instances and says why,
// and the simulator reports physics_diverged for absurd physics instead of writing NaNs.
//
// The wall-clock bounds are generous safety nets (4x the limit, more under the sanitizers), not
// timing measurements: a planner that ignored its limit would run for minutes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/validator.h"
#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/validator.h"
#include "support/tabletop_scenes.h"

namespace rearrange {
namespace {

namespace tt = rearrange::tabletop;
namespace lat = rearrange::lattice;

constexpr double kLimit = 0.5;  // [s] given to every planner
#ifdef REARRANGE_SANITIZE_BUILD
constexpr double kBound = 8.0;  // [s] ASan + UBSan make every step several times slower
#else
constexpr double kBound = 2.0;  // [s]
#endif

double secondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One planner of either family under the time limit; checks that it returns in time.
template <typename Registry, typename InstanceT>
auto solveWithinLimit(const Registry& registry, const std::string& name, const InstanceT& inst) {
  auto planner = registry.create(name);
  Rng rng(3);
  decltype(planner->solve(inst, Termination(), rng)) plan;
  const double s = secondsOf([&] { plan = planner->solve(inst, Termination::timeLimit(kLimit), rng); });
  EXPECT_LT(s, kBound) << name << " ignored its " << kLimit << " s limit";
  return plan;
}

// Runs every tabletop planner with the time limit; checks it returns in time with one of the
// `allowed` statuses, and that the status agrees with its plan.
void eachTabletopPlanner(const tt::Instance& inst, const std::vector<tt::SolveStatus>& allowed) {
  for (const std::string& name : tt::tabletopPlanners().names()) {
    SCOPED_TRACE(name);
    const tt::Plan plan = solveWithinLimit(tt::tabletopPlanners(), name, inst);
    if (plan.status == tt::SolveStatus::kSolved) {
      const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
      EXPECT_TRUE(v.valid) << v.reason;
      EXPECT_NEAR(v.cost.total, plan.cost.total, 1e-9);
    } else {
      EXPECT_TRUE(plan.actions.empty()) << "a plan without the status solved";
    }
    EXPECT_NE(std::find(allowed.begin(), allowed.end(), plan.status), allowed.end())
        << tt::solveStatusName(plan.status);
  }
}

// Two disks that fill a 2 x 1 table swap places: there is no free space anywhere, so no disk
// can move at all.
TEST(Fault, TabletopPlannersGiveUpWhenThereIsNoFreeSpaceAnywhere) {
  tt::InstanceDef def;
  def.table = {2.0, 1.0};
  def.robot = {tt::RobotType::kStationary, {1.0, 0.0}};
  def.disks = {{0, 0.5, {0.5, 0.5}, {1.5, 0.5}}, {1, 0.5, {1.5, 0.5}, {0.5, 0.5}}};
  const tt::Instance inst = tt::Instance::create(def);
  eachTabletopPlanner(inst, {tt::SolveStatus::kInfeasible, tt::SolveStatus::kTimedOut});
}

TEST(Fault, TabletopPlannersStopInTimeOnSixtyObjectsAtHalfDensity) {
  tt::GeneratorDef def;
  def.objects = 60;
  def.density = 0.5;
  Rng rng(2026);
  const tt::Instance inst = tt::generateInstance(def, rng);
  eachTabletopPlanner(inst, {tt::SolveStatus::kSolved, tt::SolveStatus::kTimedOut});
}

// A 40 x 40 lattice (1600 objects) with three buffers: too big for the exact planner, and more
// than half a second of work for the searching ones.
TEST(Fault, LatticePlannersStopInTimeOnALargeLattice) {
  lat::GeneratorDef def;
  def.rows = 40;
  def.cols = 40;
  def.buffers = 3;
  Rng rng(5);
  const lat::Instance inst = lat::generateInstance(def, rng);
  for (const std::string& name : lat::latticePlanners().names()) {
    SCOPED_TRACE(name);
    const lat::Plan plan = solveWithinLimit(lat::latticePlanners(), name, inst);
    if (plan.status == lat::SolveStatus::kSolved) {
      const lat::ValidationResult v = lat::validatePlan(inst, plan.operations);
      EXPECT_TRUE(v.valid) << v.reason;
    } else {
      EXPECT_TRUE(plan.operations.empty()) << lat::solveStatusName(plan.status);
      EXPECT_FALSE(plan.stats.message.empty()) << "no plan, and no reason given";
    }
  }
}

// Every number in the report is finite: nlohmann writes NaN and infinity as null, so a NaN
// anywhere in the report shows up as a null where a number belongs.
void expectNoNonFiniteNumbers(const Json& j, const std::string& path) {
  if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << path;
  }
  if (j.is_null()) {
    EXPECT_EQ(path, "failures.action") << "null at " << path;
  }
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it)
      expectNoNonFiniteNumbers(it.value(), path.empty() ? it.key() : path + "." + it.key());
  if (j.is_array())
    for (const Json& e : j) expectNoNonFiniteNumbers(e, path);
}

void expectDivergenceReported(const sim::SimConfig& cfg) {
  const tt::Instance inst = testing::swapScene();
  tt::Plan plan;
  plan.actions = testing::swapScenePlan();
  const sim::SimReport r = sim::simulatePlan(inst, plan, cfg);
  EXPECT_FALSE(r.success);
  bool diverged = false;
  for (const sim::Failure& f : r.failures) diverged = diverged || f.kind == sim::FailureKind::kPhysicsDiverged;
  EXPECT_TRUE(diverged) << sim::reportToJson(r).dump(2);
  const Json j = sim::reportToJson(r);
  expectNoNonFiniteNumbers(j, "");
  EXPECT_EQ(j.dump().find("NaN"), std::string::npos);
}

TEST(Fault, AbsurdTimeStepIsReportedAsDivergenceWithoutNaNs) {
  sim::SimConfig cfg;
  cfg.world.time_step = 0.5;  // [s] instead of 1/240
  expectDivergenceReported(cfg);
}

TEST(Fault, AbsurdMassIsReportedAsDivergenceWithoutNaNs) {
  sim::SimConfig cfg;
  cfg.world.disk_density = 1e30;  // [kg/m^3]: disks as heavy as stars
  expectDivergenceReported(cfg);
}

// A step that cannot advance the clock is misuse, refused before any stepping.
TEST(Fault, ZeroOrNaNTimeStepIsRefused) {
  const tt::Instance inst = testing::swapScene();
  tt::Plan plan;
  plan.actions = testing::swapScenePlan();
  for (const double dt : {0.0, -1.0, std::nan("")}) {
    sim::SimConfig cfg;
    cfg.world.time_step = dt;
    EXPECT_THROW(sim::simulatePlan(inst, plan, cfg), std::invalid_argument) << dt;
  }
}

}  // namespace
}  // namespace rearrange
