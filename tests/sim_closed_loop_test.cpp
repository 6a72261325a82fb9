// Closed-loop execution (issue 14): with a 3 mm grasp miss against a 5 mm tolerance, the default
// scene's TRLB plan succeeds in closed loop from pixels on every episode with nothing disturbed
// (open loop fails most of them: sim_perturbation_test); provoked faults are recovered from: an
// object pushed away between two actions (corrected where it is seen), a dropped object
// (re-planned), a start pose 10 mm off (picked where it is seen). Without closed_loop the report
// has none of the closed-loop fields.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/common/termination.h"
#include "rearrange/render/pixel_observer.h"
#include "rearrange/render/simulation_report.h"
#include "rearrange/sim/executor.h"
#include "rearrange/sim/rollout.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::sim {
namespace {

namespace tt = rearrange::tabletop;
const std::string kScenes = REARRANGE_SCENES;

tt::Plan trlbPlan(const tt::Instance& inst) {
  const auto& entry = tt::tabletopPlanners().get("trlb");
  auto planner = entry.factory(PlannerOptions::fromText(entry.options, {}, "trlb"));
  Rng rng(1);
  return planner->solve(inst, Termination::timeLimit(60.0), rng);
}

SimConfig closedLoop(ObserveMode mode) {
  SimConfig cfg;
  cfg.closed_loop = ClosedLoopDef{};
  cfg.closed_loop->observe = mode;
  return cfg;
}

bool nothingDisturbed(const Json& report) {
  for (const Json& o : report["objects"])
    if (o["disturbed"].get<bool>()) return false;
  return true;
}

TEST(SimClosedLoop, ThreeMillimetreGraspMissIsCorrectedFromPixels) {
  const tt::Instance inst = tt::readInstanceFile(kScenes + "/default.json");
  const tt::Plan plan = trlbPlan(inst);
  ASSERT_EQ(plan.status, tt::SolveStatus::kSolved);
  SimConfig cfg = closedLoop(ObserveMode::kPixels);
  cfg.tolerance_mm = 5;
  cfg.perturbation = Perturbation{};
  cfg.perturbation->grasp_offset_mm = 3;
  render::usePixelEyes(cfg, inst);
  RolloutDef def;
#ifdef REARRANGE_SANITIZE_BUILD
  def.episodes = 1;
#else
  def.episodes = 3;
#endif
  def.jobs = 2;
  def.seed = 1;  // the seeds of the open-loop test, which fail
  const std::vector<Json> reports = rolloutTabletop(inst, plan, cfg, def);
  const Json summary = rolloutSummary(reports, "tabletop", "max_goal_error_mm", 0);
  EXPECT_EQ(summary["success_rate"].get<double>(), 1.0) << summary.dump(2);
  EXPECT_LE(summary["max_goal_error_mm"]["max"].get<double>(), 2.5);
  for (const Json& r : reports) {
    EXPECT_TRUE(nothingDisturbed(r)) << r.dump(2);
    EXPECT_EQ(r["closed_loop"]["observe"], "pixels");
    int adjustments = 0;
    for (const Json& o : r["objects"]) adjustments += o["place_adjustments"].get<int>();
    EXPECT_GT(adjustments, 0);  // the misses were seen and taken out before the releases
  }
}

// swap4: four objects; its plan's first action puts an object at its goal.
struct Swap4 {
  tt::Instance inst = tt::readInstanceFile(kScenes + "/swap4.json");
  tt::Plan plan = tt::readPlanFile(kScenes + "/swap4.plan.json");
  int first_at_goal() const {
    for (const tt::Action& a : plan.actions)
      if ((a.place - inst.disk(static_cast<std::size_t>(inst.indexOf(a.object))).goal).norm() < 1e-9) return a.object;
    return -1;
  }
};

TEST(SimClosedLoop, AnObjectPushedOffItsGoalIsCorrected) {
  const Swap4 s;
  ASSERT_GE(s.first_at_goal(), 0);
  // after the action that placed it, find when: push it 15 mm before the last action
  for (bool closed : {false, true}) {
    SimConfig cfg = closed ? closedLoop(ObserveMode::kPixels) : SimConfig{};
    render::usePixelEyes(cfg, s.inst);
    cfg.faults.push_back({Fault::kPush, static_cast<int>(s.plan.actions.size()) - 1, s.first_at_goal(), {15, 0}});
    const SimReport r = simulatePlan(s.inst, s.plan, cfg);
    const Json j = reportToJson(r);
    if (!closed) {
      EXPECT_FALSE(r.success);
      EXPECT_GT(r.max_goal_error_mm, 10);
      EXPECT_FALSE(j.contains("corrections"));
      continue;
    }
    EXPECT_TRUE(r.success) << j.dump(2);
    ASSERT_GE(r.corrections.size(), 1u);
    EXPECT_EQ(r.corrections[0].object, s.first_at_goal());
    EXPECT_GT(r.corrections[0].observed_error_mm, 12);
    EXPECT_LT(r.corrections[0].observed_error_mm, 18);
    EXPECT_LE(r.max_goal_error_mm, 2.5);
  }
}

TEST(SimClosedLoop, ADroppedObjectIsReplanned) {
  const Swap4 s;
  SimConfig cfg = closedLoop(ObserveMode::kPhysics);
  cfg.faults.push_back({Fault::kDrop, 1, 0, {0, 0}});
  const SimReport r = simulatePlan(s.inst, s.plan, cfg);
  const Json j = reportToJson(r);
  EXPECT_TRUE(r.success) << j.dump(2);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures[0].kind, sim::FailureKind::kObjectDropped);
  EXPECT_TRUE(r.failures[0].recovered);
  ASSERT_FALSE(r.replans.empty());
  EXPECT_EQ(r.replans[0].reason, "object_dropped");
  EXPECT_EQ(r.replans[0].status, "solved");
  EXPECT_GT(r.actions.size(), s.plan.actions.size());  // re-planned actions included

  // open loop: the drop ends the episode
  SimConfig open;
  open.faults = cfg.faults;
  const SimReport o = simulatePlan(s.inst, s.plan, open);
  EXPECT_FALSE(o.success);
  ASSERT_FALSE(o.failures.empty());
  EXPECT_EQ(o.failures[0].kind, sim::FailureKind::kObjectDropped);
}

TEST(SimClosedLoop, AStartPoseTenMillimetresOffIsPickedWhereItIsSeen) {
  const Swap4 s;
  const int object = s.plan.actions.front().object;
  for (bool closed : {false, true}) {
    SimConfig cfg = closed ? closedLoop(ObserveMode::kPixels) : SimConfig{};
    // a perturbation of zeros: the robot believes what it knows, not the true in-hand offset
    cfg.perturbation = Perturbation{};
    render::usePixelEyes(cfg, s.inst);
    cfg.faults.push_back({Fault::kPush, -1, object, {0, 10}});
    const SimReport r = simulatePlan(s.inst, s.plan, cfg);
    if (closed) {
      EXPECT_TRUE(r.success) << reportToJson(r).dump(2);
      EXPECT_LE(r.max_goal_error_mm, 2.5);
    } else {
      EXPECT_FALSE(r.success);
      EXPECT_GT(r.max_goal_error_mm, 5);
    }
  }
}

TEST(SimClosedLoop, ThePixelObserverSeesWhatPhysicsSays) {
  const Swap4 s;
  SimConfig cfg = closedLoop(ObserveMode::kPixels);
  render::usePixelEyes(cfg, s.inst);
  ASSERT_TRUE(cfg.table_observer);
  std::vector<double> errors;
  cfg.observer = [&](SimEvent event, int, const World& world) {
    if (event != SimEvent::kPlaced && event != SimEvent::kEnd) return;
    const auto seen = cfg.table_observer(world);
    for (std::size_t i = 0; i < seen.size(); ++i)
      if (seen[i]) errors.push_back((*seen[i] - world.diskPose(i).translation().head<2>() / cfg.world_scale).norm() * 1000);
  };
  const SimReport r = simulatePlan(s.inst, s.plan, cfg);
  EXPECT_TRUE(r.success);
  ASSERT_GT(errors.size(), 8u);
  for (double e : errors) EXPECT_LT(e, 1.0);  // instance mm, at 1 ID pixel per instance mm
}

TEST(SimClosedLoop, BadClosedLoopValuesNameTheFlag) {
  const Swap4 s;
  SimConfig cfg = closedLoop(ObserveMode::kPhysics);
  cfg.closed_loop->replan_planner = "nope";
  try {
    render::simulateTabletop(s.inst, s.plan, cfg, std::nullopt);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--replan-planner"), std::string::npos) << e.what();
  }
  cfg.closed_loop->replan_planner = "trlb";
  cfg.closed_loop->max_corrections = -1;
  EXPECT_THROW(render::simulateTabletop(s.inst, s.plan, cfg, std::nullopt), InputError);
}

// Faults come from a JSON list (--faults FILE, Python faults=[...]) whose bad fields are named,
// and the report lists those provoked.
TEST(SimClosedLoop, FaultsFromJsonNameTheirBadFieldsAndTheReportListsThem) {
  const std::vector<Fault> f = faultsFromJson(
      parseJson(R"([{"kind": "push", "action": -1, "object": 2, "offset_mm": [10, 0]}, {"kind": "drop", "action": 1}])", "f"),
      "f");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].kind, Fault::kPush);
  EXPECT_EQ(f[0].action, -1);
  EXPECT_EQ(f[0].offset_mm.x(), 10.0);
  EXPECT_EQ(f[1].kind, Fault::kDrop);
  EXPECT_EQ(faultsToJson(faultsFromJson(faultsToJson(f), "again")), faultsToJson(f));
  const std::pair<const char*, const char*> bad[] = {
      {R"({"kind": "push"})", "f: must"},
      {R"([{"kind": "shove", "action": 0}])", "f[0].kind"},
      {R"([{"kind": "push", "action": 0, "object": 2, "offset_mm": [1]}])", "f[0].offset_mm"},
      {R"([{"kind": "drop", "action": -1}])", "f[0].action"},
      {R"([{"kind": "drop", "action": 0, "object": 3}])", "f[0].object"},
  };
  for (const auto& [text, field] : bad) {
    try {
      faultsFromJson(parseJson(text, "f"), "f");
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  const Swap4 s;
  SimConfig cfg;
  cfg.faults = {f[0]};
  cfg.faults[0].object = 99;
  EXPECT_THROW(simulatePlan(s.inst, s.plan, cfg), InputError);
  cfg.faults[0].object = s.inst.disk(0).id;
  const Json report = reportToJson(simulatePlan(s.inst, s.plan, cfg));
  ASSERT_TRUE(report.contains("faults"));
  EXPECT_EQ(report["faults"][0]["kind"], "push");
  EXPECT_FALSE(reportToJson(simulatePlan(s.inst, s.plan)).contains("faults"));
}

}  // namespace
}  // namespace rearrange::sim
