// A planner of one's own (issue 13): registered through the public call of each family, it is
// listed and created by name with typed options, and every plan it offers is re-checked by the
// independent validator like those of the built-in planners.
#include <gtest/gtest.h>

#include <stdexcept>

#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange {
namespace {

namespace tt = rearrange::tabletop;
namespace lat = rearrange::lattice;

const std::string kScenes = REARRANGE_SCENES;

// Moves every object straight from start to goal, in id order, `passes` times over (a typed
// option): valid exactly when no goal is blocked, and never cheaper on later passes.
class DirectPlanner : public tt::Planner {
 public:
  explicit DirectPlanner(int passes) : passes_(passes) {}
  std::string name() const override { return "test-direct"; }

 protected:
  SolveStatus doSolve(tt::SolveContext& ctx) override {
    for (int p = 0; p < passes_ && !ctx.shouldStop(); ++p) {
      ctx.countIteration();
      std::vector<tt::Action> actions;
      for (const tt::Disk& d : ctx.instance().disks())
        if ((d.start - d.goal).norm() > 0) actions.push_back({d.id, d.start, d.goal});
      ctx.offer(actions);
    }
    return SolveStatus::kSolved;
  }

 private:
  int passes_;
};

void registerDirectOnce() {
  static const bool done = [] {
    tt::registerPlanner({"test-direct", "every object straight to its goal",
                         {{"passes", OptionType::kInt, "1", "how many times to offer the plan"}},
                         [](const PlannerOptions& o) {
                           return std::make_unique<DirectPlanner>(static_cast<int>(o.getInt("passes")));
                         }});
    return true;
  }();
  (void)done;
}

TEST(CustomPlanner, ARegisteredPlannerIsListedCreatedAndValidated) {
  registerDirectOnce();
  const auto names = tt::tabletopPlanners().names();
  EXPECT_NE(std::find(names.begin(), names.end(), "test-direct"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "trlb"), names.end());  // the built-ins stay

  // a scene where straight moves are blocked (a swap): the validator rejects the offer
  const tt::Instance swap = tt::readInstanceFile(kScenes + "/swap4.json");
  auto planner = tt::tabletopPlanners().create("test-direct", {"passes=2"});
  Rng rng(1);
  const tt::Plan rejected = planner->solve(swap, Termination::timeLimit(5), rng);
  EXPECT_NE(rejected.status, SolveStatus::kSolved);
  EXPECT_EQ(rejected.stats.counters.at("rejected_invalid_plans"), 2);  // each invalid offer is counted
  EXPECT_TRUE(rejected.actions.empty());

  // a scene where they are not: the plan is kept, and the validator agrees on its cost
  tt::InstanceDef def;
  def.table = tt::Table{1, 1};
  def.robot.start = tt::Vec2(0.5, 0);
  def.manipulation_cost = 0.001;
  def.disks = {{0, 0.05, tt::Vec2(0.2, 0.2), tt::Vec2(0.2, 0.8)}, {1, 0.05, tt::Vec2(0.8, 0.2), tt::Vec2(0.8, 0.8)}};
  const tt::Instance free_goals = tt::Instance::create(def);
  const tt::Plan plan = planner->solve(free_goals, Termination::timeLimit(5), rng);
  ASSERT_EQ(plan.status, SolveStatus::kSolved);
  EXPECT_EQ(plan.planner, "test-direct");
  const tt::ValidationResult v = tt::validatePlan(free_goals, plan.actions);
  EXPECT_TRUE(v.valid) << v.reason;
  EXPECT_DOUBLE_EQ(v.cost.total, plan.cost.total);
}

TEST(CustomPlanner, BadRegistrationsAreRefused) {
  registerDirectOnce();
  const auto factory = [](const PlannerOptions&) { return std::make_unique<DirectPlanner>(1); };
  EXPECT_THROW(tt::registerPlanner({"test-direct", "again", {}, factory}), std::invalid_argument);
  EXPECT_THROW(tt::registerPlanner({"trlb", "shadowing a built-in", {}, factory}), std::invalid_argument);
  EXPECT_THROW(tt::registerPlanner({"has space", "", {}, factory}), std::invalid_argument);
  EXPECT_THROW(tt::registerPlanner({"a/b", "", {}, factory}), std::invalid_argument);
  EXPECT_THROW(tt::registerPlanner({"no-factory", "", {}, {}}), std::invalid_argument);
  // typed options are checked when the planner is created
  EXPECT_THROW(tt::tabletopPlanners().create("test-direct", {"passes=many"}), InputError);
}

// The lattice family has the same call: a planner that lifts nothing is never solved.
class IdlePlanner : public lat::Planner {
 public:
  std::string name() const override { return "test-idle"; }

 protected:
  SolveStatus doSolve(lat::SolveContext& ctx) override {
    ctx.offer({});  // the empty plan: valid only when every object is home
    return SolveStatus::kSolved;
  }
};

TEST(CustomPlanner, TheLatticeFamilyRegistersToo) {
  static const bool done = [] {
    lat::registerPlanner({"test-idle", "offers the empty plan", {},
                          [](const PlannerOptions&) { return std::make_unique<IdlePlanner>(); }});
    return true;
  }();
  (void)done;
  const lat::Instance inst = lat::readInstanceFile(kScenes + "/lattice/fig3-1x8.json");
  Rng rng(1);
  const lat::Plan plan = lat::latticePlanners().create("test-idle")->solve(inst, Termination::timeLimit(1), rng);
  EXPECT_NE(plan.status, SolveStatus::kSolved);
  EXPECT_EQ(plan.stats.counters.at("rejected_invalid_plans"), 1);
}

}  // namespace
}  // namespace rearrange
