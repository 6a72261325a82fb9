// Determinism through the real command-line program (issue 9): for every registered planner of
// both families (new planners join by registering), the same seed under an iteration budget
// gives the same plan file on two runs; `simulate` twice gives the same report and, with
// --render, the same images byte for byte.
//
// Plan files also carry wall-clock figures (stats.planning_time_s, time_to_first_s,
// time_to_best_s and the seconds column of stats.trace); those are blanked before the byte
// comparison, as wall_time_s is in simulation reports. Everything else must be identical.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "rearrange/common/json_reader.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/tabletop/planner.h"
#include "support/cli_runner.h"

namespace rearrange {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::readText;
using testing::runCli;
using testing::ScratchDir;

const std::string kScenes = REARRANGE_SCENES;

// The plan file's text with its wall-clock figures blanked.
std::string withoutWallClock(const std::string& plan_text) {
  Json j = parseJson(plan_text, "plan");
  Json& stats = j["stats"];
  for (const char* key : {"planning_time_s", "time_to_first_s", "time_to_best_s"})
    if (stats.contains(key)) stats[key] = "(wall clock)";
  if (stats.contains("trace"))
    for (Json& point : stats["trace"]) point[0] = "(wall clock)";
  return j.dump(2);
}

// Plans twice with the same seed and budget; returns the first plan's text.
std::string expectSamePlanTwice(const std::string& command, const std::string& instance,
                                const std::string& planner, const ScratchDir& dir) {
  // the iteration budget ends the search; the time limit is only a safety net
  const std::string args = command + " " + instance + " --planner " + planner +
                           " --seed 7 --iterations 40 --time-limit 120 -o ";
  const CliResult a = runCli(args + dir.file("a.json"));
  const CliResult b = runCli(args + dir.file("b.json"));
  EXPECT_LE(a.exit_code, 1) << a.err;
  EXPECT_LE(b.exit_code, 1) << b.err;
  const std::string first = readText(dir.file("a.json"));
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(withoutWallClock(first), withoutWallClock(readText(dir.file("b.json"))));
  return first;
}

TEST(Determinism, EveryTabletopPlannerGivesTheSamePlanForTheSameSeed) {
  ScratchDir dir;
  ASSERT_EQ(runCli("generate --objects 8 --density 0.35 --seed 11 -o " + dir.file("gen.json")).exit_code, 0);
  const auto names = tabletop::tabletopPlanners().names();
  ASSERT_GE(names.size(), 5u);
  for (const std::string& name : names)
    for (const std::string& inst : {kScenes + "/swap4.json", dir.file("gen.json")}) {
      SCOPED_TRACE(name + " on " + inst);
      const std::string plan = expectSamePlanTwice("plan", inst, name, dir);
      EXPECT_NE(plan.find("\"planner\": \"" + name + "\""), std::string::npos);
    }
}

TEST(Determinism, EveryLatticePlannerGivesTheSamePlanForTheSameSeed) {
  ScratchDir dir;
  const auto names = lattice::latticePlanners().names();
  ASSERT_GE(names.size(), 5u);
  for (const std::string& name : names)
    for (const std::string& inst : {kScenes + "/lattice/fig3-1x8.json", kScenes + "/lattice/ref-4x4.json"}) {
      SCOPED_TRACE(name + " on " + inst);
      const std::string plan = expectSamePlanTwice("lattice plan", inst, name, dir);
      EXPECT_NE(plan.find("\"planner\": \"" + name + "\""), std::string::npos);
    }
}

// Every file under `dir`, by path relative to it.
std::map<std::string, std::string> filesUnder(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = readText(e.path().string());
  return files;
}

// The report's text without its wall time, and with the evidence folder's name neutral.
std::string comparableReport(const std::string& path, const std::string& evidence_dir) {
  Json j = parseJson(readText(path), path);
  EXPECT_TRUE(j.contains("wall_time_s"));
  j.erase("wall_time_s");
  std::string text = j.dump(2);
  for (std::size_t p = text.find(evidence_dir); p != std::string::npos; p = text.find(evidence_dir, p))
    text.replace(p, evidence_dir.size(), "EVIDENCE");
  return text;
}

TEST(Determinism, SimulateTwiceGivesTheSameReportAndTheSameImages) {
  ScratchDir dir;
  const std::string args = "simulate " + kScenes + "/swap4.json " + kScenes + "/swap4.plan.json";
  // small pictures and few frames: the comparison is about bytes, not looks
  const std::string render = " --width 160 --height 120 --fps 2 --render ";
  for (const char* run : {"1", "2"}) {
    const CliResult r = runCli(args + " -o " + dir.file(std::string("report") + run + ".json") + render +
                               dir.file(std::string("evidence") + run));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(comparableReport(dir.file("report1.json"), dir.file("evidence1")),
            comparableReport(dir.file("report2.json"), dir.file("evidence2")));
  const auto first = filesUnder(dir.file("evidence1"));
  const auto second = filesUnder(dir.file("evidence2"));
  // the verification images: the final state and the ID-render check behind image_check
  ASSERT_TRUE(first.count("final.png"));
  ASSERT_TRUE(first.count("start.png"));
  ASSERT_EQ(first.size(), second.size());
  for (const auto& [name, bytes] : first) {
    ASSERT_TRUE(second.count(name)) << name;
    EXPECT_TRUE(bytes == second.at(name)) << name << " differs between two runs";
  }
}

}  // namespace
}  // namespace rearrange
