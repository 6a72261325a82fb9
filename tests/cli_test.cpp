// The command-line program: exit codes, messages that name the field, and no output file on
// any failure.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "rearrange/common/json_reader.h"
#include "support/cli_process.h"
#include "support/cli_runner.h"

namespace rearrange::testing {
namespace {

const std::string kScenes = REARRANGE_SCENES;

TEST(CliTest, HelpAndUsage) {
  EXPECT_EQ(runCli("--help").exit_code, 0);
  EXPECT_EQ(runCli("").exit_code, 2);
  const CliResult r = runCli("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command"), std::string::npos);
  for (const char* cmd : {"generate", "import-trlb", "validate", "plan"}) {
    const CliResult h = runCli(std::string(cmd) + " --help");
    EXPECT_EQ(h.exit_code, 0) << cmd;
    EXPECT_NE(h.out.find("rearrange " + std::string(cmd)), std::string::npos) << cmd;
  }
}

TEST(CliTest, GenerateWritesAValidInstanceAndIsReproducible) {
  ScratchDir dir;
  ASSERT_EQ(runCli("generate --objects 12 --density 0.3 --robot mobile --seed 5 -o " + dir.file("a.json")).exit_code, 0);
  const CliResult again = runCli("generate --objects 12 --density 0.3 --robot mobile --seed 5");
  ASSERT_EQ(again.exit_code, 0);
  EXPECT_EQ(readText(dir.file("a.json")), again.out);
  EXPECT_NE(again.out.find("\"mobile\""), std::string::npos);
}

TEST(CliTest, GenerateWithAReachDrawsTheSameArrangements) {
  const std::string args = "generate --objects 9 --density 0.25 --robot mobile --table 2,1 --seed 3 --name r";
  const CliResult plain = runCli(args);
  const CliResult reach = runCli(args + " --reach 0.6");
  ASSERT_EQ(reach.exit_code, 0) << reach.err;
  EXPECT_EQ(plain.out.find("reach"), std::string::npos);
  // the same instance with robot.reach after robot.start
  Json with = parseJson(reach.out, "with");
  EXPECT_EQ(with["robot"]["reach"], 0.6);
  with["robot"].erase("reach");
  EXPECT_EQ(with.dump(2) + "\n", plain.out);
}

TEST(CliTest, ValidateTheScriptedScene) {
  const CliResult r = runCli("validate " + kScenes + "/swap4.json " + kScenes + "/swap4.plan.json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"valid\":true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"actions\":5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"total\":4.673537"), std::string::npos) << r.out;
}

TEST(CliTest, InvalidPlanExitsOne) {
  ScratchDir dir;
  const std::string plan = dir.write("p.json", R"({"type": "tabletop-plan", "actions": [
      {"object": 0, "pick": [0.3, 0.5], "place": [0.7, 0.5]}]})");
  const CliResult r = runCli("validate " + kScenes + "/swap4.json " + plan);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("\"valid\":false"), std::string::npos);
  EXPECT_NE(r.out.find("overlaps object 1"), std::string::npos) << r.out;
}

struct BadCall {
  std::string args;
  const char* message;
};

TEST(CliTest, BadInputExitsTwoNamingTheFieldAndWritesNothing) {
  ScratchDir dir;
  const std::string bad_radius = dir.write("bad.json", R"({"type": "tabletop", "table": {"size": [1, 1]},
      "robot": {"type": "stationary", "start": [0.5, 0]}, "manipulation_cost": 1,
      "objects": [{"id": 0, "radius": -0.1, "start": [0.5, 0.5], "goal": [0.5, 0.5]}]})");
  const std::string out = dir.file("out.json");
  const std::string swap = kScenes + "/swap4.json";
  const std::vector<BadCall> calls = {
      {"generate --objects 10 --density 0.95 -o " + out, "--density"},
      {"generate --objects ten --density 0.2 -o " + out, "--objects: must be an integer"},
      {"generate --density 0.2 -o " + out, "--objects: is required"},
      {"generate --objects 10 --density 0.2 --robot car -o " + out, "--robot"},
      {"generate --objects 10 --density 0.2 --table 1 -o " + out, "--table"},
      {"generate --objects 10 --density 0.2 --colour red -o " + out, "--colour: unknown option"},
      {"generate --objects 10 --density 0.2 -o /nonexistent-dir/x.json", "cannot write"},
      {"validate " + bad_radius + " " + kScenes + "/swap4.plan.json", "objects[0].radius: must be positive, got -0.1"},
      {"validate " + dir.file("missing.json") + " " + kScenes + "/swap4.plan.json", "cannot read"},
      {"validate " + swap, "usage"},
      {"validate " + swap + " " + swap, "type: must be \"tabletop-plan\""},
      {"plan " + swap + " --planner no-such-planner -o " + out, "--planner: unknown planner"},
      {"plan " + swap + " --planner trlb --time-limit -1 -o " + out, "--time-limit: must be positive"},
      {"plan " + swap + " --planner trlb --time-limit abc -o " + out, "--time-limit: must be a finite number"},
      {"plan " + swap + " --planner trlb --seed -4 -o " + out, "--seed"},
      {"plan " + bad_radius + " --planner trlb -o " + out, "objects[0].radius"},
      {"import-trlb " + swap + " " + swap + " -o " + out, "Object_Radius: is missing"},
  };
  for (const BadCall& c : calls) {
    const CliResult r = runCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  // only the input written above is left: no temporary files either
  EXPECT_EQ(dir.count(), 1u);
}

// swap4 with a mobile robot, and a reach when given (issue 16).
std::string mobileSwap4(const std::string& reach = "") {
  std::string text = readText(kScenes + "/swap4.json");
  const std::string from = R"("type": "stationary", "start": [0.5, 0.0])";
  const std::string to = R"("type": "mobile", "start": [0.5, 0.0])" + (reach.empty() ? "" : ", \"reach\": " + reach);
  return text.replace(text.find(from), from.size(), to);
}

// The "total" of a validate line's cost.
double totalOf(const std::string& validate_line) {
  const std::size_t at = validate_line.find("\"total\":");
  return at == std::string::npos ? -1 : std::stod(validate_line.substr(at + 8));
}

TEST(CliTest, StandsGivesEveryActionItsStandsAndNeverRaisesTheCost) {
  ScratchDir dir;
  const std::string plan = kScenes + "/swap4.plan.json";
  for (const std::string reach : {"", "0.3", "0.45"}) {
    SCOPED_TRACE("reach " + reach);
    const std::string inst = dir.write("i" + reach + ".json", mobileSwap4(reach));
    const CliResult before = runCli("validate " + inst + " " + plan);
    ASSERT_EQ(before.exit_code, 0) << before.out;
    const std::string out = dir.file("p" + reach + ".json");
    const CliResult r = runCli("stands " + inst + " " + plan + " -o " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("stands: travel "), std::string::npos) << r.err;
    const std::string text = readText(out);
    EXPECT_NE(text.find("\"pick_stand\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"place_stand\""), std::string::npos) << text;
    const CliResult after = runCli("validate " + inst + " " + out);
    ASSERT_EQ(after.exit_code, 0) << after.out;
    EXPECT_LE(totalOf(after.out), totalOf(before.out));
    // the same bytes again, and on stdout without -o
    EXPECT_EQ(runCli("stands " + inst + " " + plan).out, text);
  }
  // without reach one stand, where the base starts, serves everything: only manipulation is left
  const CliResult none = runCli("validate " + dir.file("i.json") + " " + dir.file("p.json"));
  EXPECT_NE(none.out.find("\"travel\":0.0"), std::string::npos) << none.out;
}

TEST(CliTest, PlanOptimizeStands) {
  ScratchDir dir;
  const std::string inst = dir.write("i.json", mobileSwap4("0.5"));
  const CliResult plain = runCli("plan " + inst + " --planner trlb --seed 2");
  const CliResult with = runCli("plan " + inst + " --planner trlb --seed 2 --optimize-stands");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(with.exit_code, 0) << with.err;
  // without the flag nothing about stands appears, reach or not
  EXPECT_EQ(plain.out.find("stand"), std::string::npos);
  EXPECT_NE(with.out.find("\"pick_stand\""), std::string::npos);
  EXPECT_NE(with.err.find("stands: travel "), std::string::npos) << with.err;
  const std::string a = dir.write("a.json", plain.out), b = dir.write("b.json", with.out);
  const CliResult va = runCli("validate " + inst + " " + a), vb = runCli("validate " + inst + " " + b);
  ASSERT_EQ(vb.exit_code, 0) << vb.out;
  EXPECT_LE(totalOf(vb.out), totalOf(va.out));
  // its lower bound is the reach model's, so below its cost (the planner's was of the model
  // without reach, which it planned in)
  const nlohmann::json planned = nlohmann::json::parse(with.out);
  EXPECT_LE(planned["stats"]["lower_bound"].get<double>(), planned["cost"]["total"].get<double>() + 1e-9) << with.out;
  // the same through an external planner: the command's plan gets its stands
  const CliResult ext = runCli("plan " + inst + " --command \"cat " + a + "\" --optimize-stands");
  EXPECT_EQ(ext.exit_code, 0) << ext.err;
  EXPECT_NE(ext.out.find("\"pick_stand\""), std::string::npos) << ext.out;
}

TEST(CliTest, ImportTrlbFromThePublicSuite) {
  const std::string base = std::string(REARRANGE_SHARED_DATA) + "/trlb-disks/D=0.4/n=30/";
  if (!std::filesystem::exists(base)) GTEST_SKIP() << "public TRLB suite not found";
  ScratchDir dir;
  const CliResult r = runCli("import-trlb " + base + "0_30_0.4.json " + base + "1_30_0.4.json --robot mobile -o " +
                             dir.file("i.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = readText(dir.file("i.json"));
  EXPECT_NE(text.find("\"mobile\""), std::string::npos);
  EXPECT_NE(text.find("\"id\": 29"), std::string::npos);
}

// Ctrl-C before any plan is an interruption, said as such (exit 130), not "no plan within the
// limit" (exit 1).
TEST(CliTest, CtrlCBeforeAnyPlanIsReportedAsAnInterruption) {
  ScratchDir dir;
  ASSERT_EQ(runCli("generate --objects 60 --density 0.6 --seed 3 -o " + dir.file("big.json")).exit_code, 0);
  CliProcess plan({"plan", dir.file("big.json"), "--planner", "orla", "--time-limit", "60", "-o",
                   dir.file("plan.json")});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  plan.signal(SIGINT);
  const CliResult r = plan.wait();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_NE(r.err.find("orla: interrupted by Ctrl-C; no plan yet"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rearrange::testing
