// The command-line program: exit codes, messages that name the field, and no output file on
// any failure.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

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
