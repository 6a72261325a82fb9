// Perturbed execution and rollouts (issue 14): strict perturbation files, start-pose draws that
// stay on the table and collision-free, no perturbation = the old bytes, a zero perturbation =
// the same physics, same seed = same report, different seeds differ, a 3 mm grasp miss against
// a 5 mm tolerance fails most open-loop episodes of the default scene, and rollouts give the
// same bytes whatever the number of jobs. A few short episodes; under REARRANGE_SANITIZE_BUILD
// the default-scene rollout keeps 2 episodes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/common/termination.h"
#include "rearrange/lattice/io.h"
#include "rearrange/sim/executor.h"
#include "rearrange/sim/lattice_executor.h"
#include "rearrange/sim/perturbation.h"
#include "rearrange/sim/rollout.h"
#include "rearrange/tabletop/geometry.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"
#include "support/cli_runner.h"

namespace rearrange::sim {
namespace {

namespace tt = rearrange::tabletop;
namespace lat = rearrange::lattice;
using rearrange::testing::CliResult;
using rearrange::testing::readText;
using rearrange::testing::runCli;
using rearrange::testing::ScratchDir;

const std::string kScenes = REARRANGE_SCENES;

Perturbation parse(const std::string& text, PerturbationFamily family = PerturbationFamily::kTabletop) {
  return perturbationFromJson(parseJson(text, "p.json"), "p.json", family);
}

// The message of the InputError that reading `text` throws ("" when none).
std::string problem(const std::string& text, PerturbationFamily family = PerturbationFamily::kTabletop) {
  try {
    parse(text, family);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A report's JSON without the field that measures wall-clock time.
std::string comparable(Json j) {
  j.erase("wall_time_s");
  return j.dump();
}

tt::Instance mobileSwap4() {
  Json j = readJsonFile(kScenes + "/swap4.json");
  j["robot"]["type"] = "mobile";
  return tt::instanceFromJson(j);
}

TEST(SimPerturbationFile, ReadsEveryField) {
  const Perturbation p = parse(
      R"({"start_pose_mm": 2, "grasp_offset_mm": 3.5, "base_pose_mm": 1, "observation_mm": 0.5,
          "friction": [0.3, 0.7], "mass_scale": [0.5, 2]})");
  EXPECT_EQ(p.start_pose_mm, 2);
  EXPECT_EQ(p.grasp_offset_mm, 3.5);
  EXPECT_EQ(p.base_pose_mm, 1);
  EXPECT_EQ(p.observation_mm, 0.5);
  ASSERT_TRUE(p.friction && p.mass_scale);
  EXPECT_EQ(p.friction->hi, 0.7);
  EXPECT_EQ(p.mass_scale->lo, 0.5);
  EXPECT_EQ(problem("{}"), "");
  EXPECT_EQ(problem(R"({"friction": [0, 0]})"), "");
}

TEST(SimPerturbationFile, BadInputNamesTheField) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {R"([1])", "p.json: must be an object"},
      {R"({"grasp_offset": 3})", "p.json.grasp_offset"},
      {R"({"start_pose_mm": -1})", "p.json.start_pose_mm: must be a non-negative"},
      {R"({"grasp_offset_mm": "3"})", "p.json.grasp_offset_mm: must be a number"},
      {R"({"base_pose_mm": -0.5})", "p.json.base_pose_mm: must be a non-negative"},
      {R"({"observation_mm": true})", "p.json.observation_mm: must be a number"},
      {R"({"friction": 0.5})", "p.json.friction: must be a range [lo, hi]"},
      {R"({"friction": [0.5]})", "p.json.friction: must be a range [lo, hi]"},
      {R"({"friction": [0.7, 0.3]})", "p.json.friction: must be a range [lo, hi] with lo <= hi"},
      {R"({"friction": [-0.1, 0.3]})", "p.json.friction[0]: must be non-negative"},
      {R"({"friction": [0.1, "x"]})", "p.json.friction[1]: must be a number"},
      {R"({"mass_scale": [0, 1]})", "p.json.mass_scale[0]: must be positive"},
      {R"({"mass_scale": [2, 1]})", "p.json.mass_scale: must be a range [lo, hi] with lo <= hi"},
  };
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(text);
    const std::string message = problem(text);
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
  }
  // the lattice takes grasp offsets and observation noise only
  EXPECT_EQ(problem(R"({"grasp_offset_mm": 1, "observation_mm": 1})", PerturbationFamily::kLattice), "");
  for (const char* key : {"start_pose_mm", "base_pose_mm", "friction", "mass_scale"}) {
    const std::string message = problem(std::string("{\"") + key + "\": 1}", PerturbationFamily::kLattice);
    EXPECT_EQ(message.rfind(std::string("p.json.") + key + ": not a lattice perturbation", 0), 0u) << message;
  }
}

TEST(SimPerturbation, StartOffsetsStayOnTheTableAndApart) {
  const tt::Instance inst = tt::readInstanceFile(kScenes + "/default.json");
  for (double std_mm : {5.0, 40.0, 1e6}) {
    SCOPED_TRACE(std_mm);
    Rng rng(3);
    const std::vector<StartDraw> draws = drawStartOffsets(inst, std_mm, rng);
    ASSERT_EQ(draws.size(), inst.disks().size());
    int moved = 0;
    for (std::size_t i = 0; i < draws.size(); ++i) {
      const tt::Disk& a = inst.disk(i);
      const tt::Vec2 p = a.start + draws[i].offset;
      EXPECT_TRUE(tt::diskOnTable(inst.table(), p, a.radius)) << "object " << a.id;
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_FALSE(tt::disksCollide(p, a.radius, inst.disk(j).start + draws[j].offset, inst.disk(j).radius))
            << a.id << " and " << inst.disk(j).id;
      EXPECT_LE(draws[i].attempts, kStartPoseAttempts);
      EXPECT_EQ(draws[i].kept_nominal, draws[i].offset.isZero());
      moved += draws[i].kept_nominal ? 0 : 1;
    }
    // 5 mm moves every object; a kilometre moves none (every draw leaves the table)
    if (std_mm == 5.0) {
      EXPECT_EQ(moved, static_cast<int>(draws.size()));
    }
    if (std_mm == 1e6) {
      EXPECT_EQ(moved, 0);
    }
  }
  Rng a(9), b(9);
  EXPECT_EQ(drawStartOffsets(inst, 0, a)[0].attempts, 0);  // nothing drawn
  EXPECT_EQ(a(), b());
}

TEST(SimPerturbation, NoneGivesTheOldReportAndZeroGivesTheSamePhysics) {
  const tt::Instance inst = tt::readInstanceFile(kScenes + "/swap4.json");
  const tt::Plan plan = tt::readPlanFile(kScenes + "/swap4.plan.json");
  const Json plain = reportToJson(simulatePlan(inst, plan));
  EXPECT_FALSE(plain.contains("perturbation"));
  SimConfig cfg;
  cfg.perturbation = Perturbation{};
  Json zero = reportToJson(simulatePlan(inst, plan, cfg));
  ASSERT_TRUE(zero.contains("perturbation"));
  EXPECT_EQ(zero["perturbation"]["grasps"].size(), 0u);
  for (Json& o : zero["objects"]) {
    EXPECT_EQ(o["observed_goal_error_mm"], o["goal_error_mm"]);  // observation_mm 0
    o.erase("observed");
    o.erase("observed_goal_error_mm");
  }
  zero.erase("perturbation");
  EXPECT_EQ(comparable(zero), comparable(plain));
}

TEST(SimPerturbation, SameSeedSameBytesDifferentSeedsDiffer) {
  const tt::Plan plan = tt::readPlanFile(kScenes + "/swap4.plan.json");
  for (const tt::Instance& inst : {tt::readInstanceFile(kScenes + "/swap4.json"), mobileSwap4()}) {
    SCOPED_TRACE(tt::robotTypeName(inst.robot().type));
    SimConfig cfg;
    cfg.perturbation = parse(
        R"({"start_pose_mm": 1, "grasp_offset_mm": 2, "base_pose_mm": 2, "observation_mm": 1,
            "friction": [0.4, 0.6], "mass_scale": [0.8, 1.2]})");
    cfg.perturbation_seed = 5;
    const Json a = reportToJson(simulatePlan(inst, plan, cfg));
    const Json b = reportToJson(simulatePlan(inst, plan, cfg));
    EXPECT_EQ(comparable(a), comparable(b));
    cfg.perturbation_seed = 6;
    const Json c = reportToJson(simulatePlan(inst, plan, cfg));
    EXPECT_NE(a["perturbation"].dump(), c["perturbation"].dump());
    EXPECT_NE(a["objects"].dump(), c["objects"].dump());
    // what was drawn: one grasp miss per action, per object friction and mass
    const Json& p = a["perturbation"];
    EXPECT_EQ(p["seed"], 5);
    EXPECT_EQ(p["grasps"].size(), plan.actions.size());
    ASSERT_EQ(p["objects"].size(), inst.disks().size());
    for (const Json& o : p["objects"]) {
      EXPECT_GE(o["friction"].get<double>(), 0.4);
      EXPECT_LT(o["friction"].get<double>(), 0.6);
      EXPECT_GE(o["mass_scale"].get<double>(), 0.8);
    }
    // base_pose_mm is for mobile bases
    EXPECT_EQ(p["base_stops"].empty(), inst.robot().type == tt::RobotType::kStationary);
  }
}

tt::Plan trlbPlan(const tt::Instance& inst) {
  auto planner = tt::tabletopPlanners().create("trlb", {});
  Rng rng(1);
  return planner->solve(inst, Termination::timeLimit(60.0), rng);
}

// The issue's acceptance, small: {"grasp_offset_mm": 3} against 5 mm fails most open-loop
// episodes of the default scene (about 0.75 per grasp stays within 5 mm; the scene needs 12+).
TEST(SimRollout, ThreeMillimetreGraspMissFailsMostOpenLoopEpisodes) {
  const tt::Instance inst = tt::readInstanceFile(kScenes + "/default.json");
  const tt::Plan plan = trlbPlan(inst);
  ASSERT_EQ(plan.status, tt::SolveStatus::kSolved);
  SimConfig cfg;
  cfg.tolerance_mm = 5;
  cfg.perturbation = parse(R"({"grasp_offset_mm": 3})");
  RolloutDef def;
#ifdef REARRANGE_SANITIZE_BUILD
  def.episodes = 2;
#else
  def.episodes = 4;
#endif
  def.jobs = 2;
  def.seed = 1;
  const std::vector<Json> reports = rolloutTabletop(inst, plan, cfg, def);
  ASSERT_EQ(reports.size(), static_cast<std::size_t>(def.episodes));
  const Json summary = rolloutSummary(reports, "tabletop", "max_goal_error_mm", 0);
  EXPECT_LT(summary["success_rate"].get<double>(), 0.5) << summary.dump(2);
  EXPECT_GT(summary["max_goal_error_mm"]["max"].get<double>(), 5.0);
  EXPECT_EQ(summary["episode_errors"], 0);
  for (const Json& r : reports) EXPECT_EQ(r["perturbation"]["grasps"].size(), plan.actions.size());
}

TEST(SimRollout, SameBytesWhateverTheJobs) {
  const tt::Instance inst = tt::readInstanceFile(kScenes + "/swap4.json");
  const tt::Plan plan = tt::readPlanFile(kScenes + "/swap4.plan.json");
  SimConfig cfg;
  cfg.perturbation = parse(R"({"grasp_offset_mm": 2, "start_pose_mm": 1})");
  RolloutDef def;
  def.episodes = 3;
  def.seed = 11;
  std::vector<std::string> runs;
  for (int jobs : {1, 3}) {
    def.jobs = jobs;
    std::string text;
    const std::vector<Json> reports = rolloutTabletop(inst, plan, cfg, def);
    for (std::size_t k = 0; k < reports.size(); ++k) {
      EXPECT_EQ(reports[k]["episode"], k);
      EXPECT_EQ(reports[k]["seed"], deriveSeed(11, k));
      text += comparable(reports[k]) + "\n";
    }
    Json summary = rolloutSummary(reports, "tabletop", "max_goal_error_mm", 0);
    text += summary.dump();
    runs.push_back(text);
  }
  EXPECT_EQ(runs[0], runs[1]);
}

TEST(SimRollout, EpisodesRunInTheirOwnProcessesAndACrashIsAFailedEpisode) {
  RolloutDef def;
  def.episodes = 5;
  def.jobs = 2;
  int calls = 0;
  std::vector<int> progress;
  def.progress = [&](int done, int total, int) {
    EXPECT_EQ(total, 5);
    progress.push_back(done);
  };
  const std::vector<Json> reports = runEpisodes(def, [&](int k, std::uint64_t seed) {
    ++calls;  // in the child: the parent's count stays 0
    if (k == 3) ::abort();
    if (k == 4) throw std::runtime_error("no such thing");
    return Json{{"success", k % 2 == 0}, {"max_goal_error_mm", k}, {"sim_time_s", 1.0}, {"s", seed}};
  });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(progress, (std::vector<int>{1, 2, 3, 4, 5}));
  ASSERT_EQ(reports.size(), 5u);
  EXPECT_EQ(reports[2]["s"], deriveSeed(1, 2));
  EXPECT_EQ(reports[3]["type"], "episode-error");
  EXPECT_NE(reports[3]["error"].get<std::string>().find("signal"), std::string::npos);
  EXPECT_NE(reports[4]["error"].get<std::string>().find("no such thing"), std::string::npos);
  const Json s = rolloutSummary(reports, "tabletop", "max_goal_error_mm", 0);
  EXPECT_EQ(s["episodes"], 5);
  EXPECT_EQ(s["successes"], 2);
  EXPECT_EQ(s["success_rate"], 0.4);
  EXPECT_EQ(s["episode_errors"], 2);
  EXPECT_EQ(s["sim_time_s"], 3.0);
  EXPECT_EQ(s["max_goal_error_mm"]["max"], 2.0);
  EXPECT_EQ(s["max_goal_error_mm"]["p50"], 1.0);
  EXPECT_DOUBLE_EQ(percentile({0, 10}, 0.95), 9.5);
  EXPECT_THROW(runEpisodes(RolloutDef{0, 1, 1, {}}, {}), std::invalid_argument);
}

TEST(SimPerturbation, LatticeGraspMissIsDrawnAndRepeatable) {
  const lat::Instance inst = lat::readInstanceFile(kScenes + "/lattice/fig3-1x8.json");
  const lat::Plan plan = lat::readPlanFile(kScenes + "/lattice/fig3-1x8.plan.json");
  LatticeSimConfig cfg;
  cfg.perturbation = parse(R"({"grasp_offset_mm": 1, "observation_mm": 0.5})", PerturbationFamily::kLattice);
  cfg.perturbation_seed = 2;
  const Json a = latticeReportToJson(simulateLatticePlan(inst, plan, cfg));
  const Json b = latticeReportToJson(simulateLatticePlan(inst, plan, cfg));
  EXPECT_EQ(comparable(a), comparable(b));
  int picks = 0;
  for (const lat::Operation& o : plan.operations) picks += o.pick != lat::kNoObject ? 1 : 0;
  EXPECT_EQ(a["perturbation"]["grasps"].size(), static_cast<std::size_t>(picks));
  EXPECT_FALSE(a["perturbation"]["definition"].contains("start_pose_mm"));
  for (const Json& c : a["cells"])
    if (!c["found"].is_null()) {
      EXPECT_TRUE(c.contains("observed_position_error_mm"));
    }
  // without a perturbation: no perturbation field, no observed errors
  const Json plain = latticeReportToJson(simulateLatticePlan(inst, plan));
  EXPECT_FALSE(plain.contains("perturbation"));
  EXPECT_FALSE(plain["cells"][0].contains("observed_position_error_mm"));
}

TEST(SimRolloutCli, SummaryLogAndBadInput) {
  ScratchDir dir;
  const std::string perturb = dir.write("p.json", R"({"grasp_offset_mm": 1})");
  const std::string args = "rollout " + kScenes + "/swap4.json --planner trlb --episodes 2 --seed 3 --perturb " + perturb;
  CliResult r = runCli(args + " --jobs 2 -o " + dir.file("s.json") + " --episodes-log " + dir.file("log.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = readJsonFile(dir.file("s.json"));
  for (const char* key : {"episodes", "successes", "success_rate", "max_goal_error_mm", "sim_time_s", "wall_time_s"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["episodes"], 2);
  EXPECT_EQ(s["planner"], "trlb");
  for (const char* key : {"p50", "p95", "max"}) EXPECT_TRUE(s["max_goal_error_mm"][key].is_number()) << key;
  const std::string log = readText(dir.file("log.jsonl"));
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 2);
  EXPECT_EQ(parseJson(log.substr(0, log.find('\n')), "line")["type"], "tabletop-sim-report");

  // bad input: exit 2 naming the field or flag, nothing written
  const std::string bad = dir.write("bad.json", R"({"grasp_offset_mm": -3})");
  r = runCli("rollout " + kScenes + "/swap4.json --planner trlb --perturb " + bad + " -o " + dir.file("x.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("grasp_offset_mm: must be a non-negative"), std::string::npos) << r.err;
  r = runCli("rollout " + kScenes + "/swap4.json --planner trlb --episodes 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--episodes"), std::string::npos) << r.err;
  r = runCli("simulate " + kScenes + "/swap4.json " + kScenes + "/swap4.plan.json --perturb " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("grasp_offset_mm"), std::string::npos) << r.err;
  const std::string lattice_bad = dir.write("lb.json", R"({"start_pose_mm": 1})");
  r = runCli("lattice simulate " + kScenes + "/lattice/fig3-1x8.json " + kScenes + "/lattice/fig3-1x8.plan.json --perturb " +
             lattice_bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("start_pose_mm: not a lattice perturbation"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.json")));
}

TEST(SimRolloutCli, RenderWritesEveryEpisodesEvidenceFolder) {
  ScratchDir dir;
  const std::string perturb = dir.write("p.json", R"({"grasp_offset_mm": 0.5})");
  const std::string args = "rollout " + kScenes + "/swap4.json --planner trlb --episodes 1 --perturb " + perturb +
                           " -o " + dir.file("s.json") + " --episodes-log " + dir.file("log.jsonl") + " --render " +
                           dir.file("ev");
  CliResult r = runCli(args + " --fps 1 --width 160 --height 120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* episode : {"episode_000"})
    for (const char* name : {"index.html", "replay.html", "summary.png", "final.png"})
      EXPECT_TRUE(std::filesystem::exists(dir.file("ev") + "/" + episode + "/" + name)) << episode << "/" << name;
  const std::string log = readText(dir.file("log.jsonl"));
  const Json first = parseJson(log.substr(0, log.find('\n')), "line");
  EXPECT_TRUE(first.contains("image_check"));
  EXPECT_NE(first["evidence"].dump().find("episode_000/replay.html"), std::string::npos);
  // a bad evidence option is exit 2 before anything is planned or written
  std::filesystem::remove_all(dir.file("ev"));
  std::filesystem::remove(dir.file("s.json"));
  r = runCli(args + " --fps 100");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--fps"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("ev")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("s.json")));
}

}  // namespace
}  // namespace rearrange::sim
