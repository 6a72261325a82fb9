// Lattice plans executed in Bullet by the KR5 with the k-buffer cup tool: every cell ends up
// with its goal object, reruns are byte-identical, corrupted plans are reported with their
// operation index, and the per-cell verdict from pixels agrees with the physics engine's.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "rearrange/common/json_reader.h"
#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/validator.h"
#include "rearrange/render/image.h"
#include "rearrange/sim/lattice_executor.h"
#include "support/cli_runner.h"
#include "support/evidence_folder.h"

namespace rearrange::sim {
namespace {

namespace lat = rearrange::lattice;
const std::string kScenes = REARRANGE_SCENES;

lat::Instance make(int rows, int cols, std::vector<int> start, int k) {
  lat::InstanceDef d;
  d.rows = rows;
  d.cols = cols;
  d.buffers = k;
  d.goal.resize(start.size());
  std::iota(d.goal.begin(), d.goal.end(), 1);
  d.start = std::move(start);
  return lat::Instance::create(std::move(d));
}

lat::Plan planOf(std::vector<lat::Operation> ops) {
  lat::Plan p;
  p.planner = "scripted";
  p.operations = std::move(ops);
  return p;
}

// 1 x 3, start 2 3 1: one cycle, four operations with one buffer.
lat::Instance threeCycle() { return make(1, 3, {2, 3, 1}, 1); }
lat::Plan threeCyclePlan() { return planOf({{1, 2, 0}, {2, 3, 2}, {3, 1, 3}, {1, 0, 1}}); }

void expectAllCorrect(const LatticeSimReport& r, const lat::Instance& inst) {
  EXPECT_TRUE(r.success);
  for (const LatticeFailure& f : r.failures) ADD_FAILURE() << "operation " << f.action << " " << f.kind << ": " << f.message;
  ASSERT_EQ(r.cells.size(), static_cast<std::size_t>(inst.cells()));
  for (const CellResult& c : r.cells) {
    EXPECT_TRUE(c.correct) << "cell " << c.cell << " holds " << c.found << ", expected " << c.expected;
    EXPECT_EQ(c.found, c.expected);
    EXPECT_LT(c.position_error_mm, 2.0) << "cell " << c.cell;
  }
  for (const OperationResult& o : r.operations) {
    EXPECT_TRUE(o.completed) << "operation " << o.index;
    EXPECT_GT(o.sim_time_s, 0.0);
  }
  EXPECT_EQ(r.cups, inst.buffers() + 1);
}

TEST(SimLattice, ScriptedPlanExecutesWithEveryCellCorrect) {
  // the paper's Fig. 3 example with two buffers: both buffers hold objects at once
  const lat::Instance inst = lat::readInstanceFile(kScenes + "/lattice/fig3-1x8.json");
  const lat::Plan plan = lat::readPlanFile(kScenes + "/lattice/fig3-1x8.plan.json");
  ASSERT_TRUE(lat::validatePlan(inst, plan.operations).valid);
  const LatticeSimReport r = simulateLatticePlan(inst, plan);
  expectAllCorrect(r, inst);
  ASSERT_EQ(r.operations.size(), plan.operations.size());
  // operation 4 (cell 4, pick 5, place 1) swaps while another cup holds nothing yet
  EXPECT_GE(r.operations[4].pick_cup, 0);
  EXPECT_GE(r.operations[4].place_cup, 0);
  EXPECT_NE(r.operations[4].pick_cup, r.operations[4].place_cup);
}

TEST(SimLattice, PlannerPlansOnSeededInstancesExecuteCorrectly) {
  struct Case {
    const char* planner;
    int rows, cols, buffers;
    std::uint64_t seed;
  };
#ifdef REARRANGE_SANITIZE_BUILD
  const std::vector<Case> cases = {{"single", 1, 4, 1, 3}, {"dp", 2, 2, 2, 5}};
#else
  const std::vector<Case> cases = {{"single", 1, 6, 1, 3}, {"dp", 1, 6, 2, 4}, {"dp", 2, 3, 2, 5}};
#endif
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.planner) + " " + std::to_string(c.rows) + "x" + std::to_string(c.cols));
    lat::GeneratorDef g;
    g.rows = c.rows;
    g.cols = c.cols;
    g.buffers = c.buffers;
    Rng rng(c.seed);
    const lat::Instance inst = lat::generateInstance(g, rng);
    const lat::Plan plan = lat::latticePlanners().create(c.planner, {})->solve(inst, Termination::timeLimit(10), rng);
    ASSERT_EQ(plan.status, lat::SolveStatus::kSolved);
    ASSERT_TRUE(lat::validatePlan(inst, plan.operations).valid);
    expectAllCorrect(simulateLatticePlan(inst, plan), inst);
  }
}

// Runs stop within one physics step of their wall-clock limit, set-up included (issue 19): a
// 15 x 15 tray mid-plan, and a 100 x 100 one, whose 10^4 objects start asleep so that steps stay
// cheap until the tool touches one.
TEST(SimLattice, RunsStopAtTheirTimeLimit) {
#ifdef REARRANGE_SANITIZE_BUILD
  const double slack = 1.0;  // one step and the report, instrumented
#else
  const double slack = 0.25;  // one step and the report
#endif
  for (const int side : {15, 100}) {
    SCOPED_TRACE(std::to_string(side) + " x " + std::to_string(side));
    lat::GeneratorDef g;
    g.rows = g.cols = side;
    Rng rng(8);
    const lat::Instance inst = lat::generateInstance(g, rng);
    const lat::Plan plan = lat::latticePlanners().create("sweep", {})->solve(inst, Termination::timeLimit(10), rng);
    ASSERT_EQ(plan.status, lat::SolveStatus::kSolved);
    LatticeSimConfig cfg;
    cfg.time_limit_s = 1.0;
    const LatticeSimReport report = simulateLatticePlan(inst, plan, cfg);
    EXPECT_FALSE(report.success);
    EXPECT_LT(report.operations.size(), plan.operations.size());
    EXPECT_LE(report.wall_time_s, cfg.time_limit_s + slack);
    if (side == 15) {
      EXPECT_TRUE(report.timed_out);
    }
  }
}

TEST(SimLattice, SecondRunGivesAnIdenticalReport) {
  Json a = latticeReportToJson(simulateLatticePlan(threeCycle(), threeCyclePlan()));
  Json b = latticeReportToJson(simulateLatticePlan(threeCycle(), threeCyclePlan()));
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a.dump(), b.dump());
}

TEST(SimLattice, CorruptedPlansAreReportedWithTheirOperationIndex) {
  const lat::Instance inst = threeCycle();
  struct Case {
    std::vector<lat::Operation> ops;
    int index;
    const char* kind;
  };
  const std::vector<Case> cases = {
      // operation 1 picks object 1 at cell 2, which holds object 3
      {{{1, 2, 0}, {2, 1, 2}, {3, 1, 3}, {1, 0, 1}}, 1, "wrong_object"},
      // operation 1 places object 3, which is not held
      {{{1, 2, 0}, {2, 0, 3}}, 1, "invalid_operation"},
      // operation 1 places into an occupied cell
      {{{1, 2, 0}, {3, 0, 2}}, 1, "cell_occupied"},
      // a cell outside the tray
      {{{7, 2, 0}}, 0, "invalid_operation"},
      // two objects held with one buffer (the second cup is only the swap slot)
      {{{1, 2, 0}, {2, 3, 0}, {3, 1, 0}}, 1, "invalid_operation"},
  };
  for (const Case& c : cases) {
    const LatticeSimReport r = simulateLatticePlan(inst, planOf(c.ops));
    EXPECT_FALSE(r.success);
    ASSERT_EQ(r.failures.size(), 1u) << c.kind;
    EXPECT_EQ(r.failures[0].action, c.index) << c.kind << ": " << r.failures[0].message;
    EXPECT_STREQ(failureKindName(r.failures[0].kind), c.kind) << r.failures[0].message;
    // operations before the faulty one were executed
    for (int i = 0; i < c.index; ++i) EXPECT_TRUE(r.operations[static_cast<std::size_t>(i)].completed);
  }
}

TEST(SimLattice, TheCornersOfAFullSizeTrayAreReached) {
  // 8 x 8 cells of 5 cm (0.4 m square, the default table's size): swap the far and near corners
  std::vector<int> start(64);
  std::iota(start.begin(), start.end(), 1);
  std::swap(start[0], start[63]);
  std::swap(start[7], start[56]);
  const lat::Instance inst = make(8, 8, start, 1);
  const lat::Plan plan = planOf({{1, 64, 0}, {64, 1, 64}, {1, 0, 1}, {8, 57, 0}, {57, 8, 57}, {8, 0, 8}});
  ASSERT_TRUE(lat::validatePlan(inst, plan.operations).valid);
  const LatticeSimReport r = simulateLatticePlan(inst, plan);
  EXPECT_DOUBLE_EQ(r.cell_size_m, 0.05);
  expectAllCorrect(r, inst);
}

TEST(SimLattice, ATrayBeyondTheArmsReachIsAnUnreachableFailure) {
  // 1 x 8 cells of 0.15 m: the end cells are 0.55 m from the base axis, beyond the KR5
  LatticeSimConfig cfg;
  cfg.cell_size = 0.15;
  const LatticeSimReport r =
      simulateLatticePlan(make(1, 8, {8, 2, 3, 4, 5, 6, 7, 1}, 1), planOf({{8, 1, 0}, {1, 8, 1}, {8, 0, 8}}), cfg);
  EXPECT_FALSE(r.success);
  ASSERT_FALSE(r.failures.empty());
  EXPECT_EQ(r.failures[0].kind, sim::FailureKind::kUnreachable) << r.failures[0].message;
}

TEST(SimLattice, EvidenceDecodesAndThePixelVerdictAgreesWithPhysics) {
  testing::ScratchDir dir;
  const std::string inst = dir.write("inst.json", lat::toText(lat::instanceToJson(threeCycle())));
  const std::string plan = dir.write("plan.json", lat::toText(lat::planToJson(threeCyclePlan())));
  const testing::CliResult r = testing::runCli("lattice simulate " + inst + " " + plan + " -o " + dir.file("report.json") +
                                               " --render " + dir.file("ev") + " --fps 2 --width 160 --height 120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json report = readJsonFile(dir.file("report.json"));
  EXPECT_TRUE(report["success"].get<bool>());
  const Json& ic = report["image_check"];
  EXPECT_TRUE(ic["success"].get<bool>());
  EXPECT_TRUE(ic["flagged"].empty());
  EXPECT_LT(ic["max_disagreement_mm"].get<double>(), 0.5);
  ASSERT_EQ(ic["cells"].size(), 3u);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(ic["cells"][c]["found"], report["cells"][c]["found"]);
    EXPECT_TRUE(ic["cells"][c]["agrees"].get<bool>());
  }
  const std::string ev = dir.file("ev");
  for (const char* name : {"start.png", "goal.png", "final.png", "op_000.png", "op_003.png"})
    EXPECT_TRUE(std::filesystem::exists(ev + "/" + name)) << name;
  // every still image at one size (so they tile) and none blank
  testing::expectEvidenceFramesOfOneSizeNotBlank(ev, 8);  // summary.png too
  EXPECT_FALSE(std::filesystem::exists(ev + "/op_004.png"));
  // the index links the summary, the operations' frames and the replay, and only files that exist
  const std::string index = testing::expectIndexLinksExist(ev, 10);
  for (const char* name : {"summary.png", "op_000.png", "op_003.png", "href=\"replay.html\"", "pixels: SUCCESS"})
    EXPECT_NE(index.find(name), std::string::npos) << name;
  for (const Json& f : report["evidence"]) EXPECT_TRUE(std::filesystem::is_regular_file(f.get<std::string>())) << f;
  EXPECT_NE(testing::readText(ev + "/replay.html").find("operation 0: cell"), std::string::npos);
  const render::GifInfo gif = render::readGifInfo(ev + "/animation.gif");
  // the three-quarter view, a rule, and the tray from above (as wide as the view at most)
  EXPECT_EQ(gif.width, 160 + 2 + 160);
  EXPECT_GT(gif.frames, 5);
}

TEST(SimLattice, TopViewAndCameraFlagsAreTheTabletopOnes) {
  testing::ScratchDir dir;
  const std::string inst = dir.write("inst.json", lat::toText(lat::instanceToJson(threeCycle())));
  const std::string plan = dir.write("plan.json", lat::toText(lat::planToJson(threeCyclePlan())));
  const std::string base = "lattice simulate " + inst + " " + plan + " -o " + dir.file("report.json") + " --render " +
                           dir.file("ev") + " --fps 1 --width 160";
  testing::CliResult r = testing::runCli(base + " --view top");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(render::readGifInfo(dir.file("ev") + "/animation.gif").width, 160);
  std::filesystem::remove(dir.file("report.json"));
  r = testing::runCli(base + " --azimuth 999");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--azimuth"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("report.json")));
}

TEST(SimLattice, BadInputExitsWithTwoAndNoReport) {
  testing::ScratchDir dir;
  const testing::CliResult r = testing::runCli("lattice simulate " + kScenes + "/lattice/fig3-1x8.json " + kScenes +
                                               "/lattice/fig3-1x8.plan.json --tolerance -1 -o " + dir.file("r.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--tolerance"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("r.json")));
}

}  // namespace
}  // namespace rearrange::sim
