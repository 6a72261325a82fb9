// External planners in a sweep (issue 13): a spec's planner may be a command in any language. It
// gets the instance on stdin and its limits in the environment, prints a plan, and is re-checked
// by the validator like every built-in planner. Whatever the command does (garbage, a non-zero
// exit, sleeping past its limit, an invalid plan, not existing) becomes a row, and the sweep goes
// on.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <nlohmann/json.hpp>

#include "support/cli_runner.h"

namespace rearrange::testing {
namespace {

using Json = nlohmann::ordered_json;

const std::string kExample = std::string(REARRANGE_SCENES) + "/../examples/external_planner";

std::map<std::string, Json> rowsByPlanner(const std::string& log) {
  std::ifstream in(log);
  std::map<std::string, Json> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    Json row = Json::parse(line);
    out[row["planner"].get<std::string>()] = row;
  }
  return out;
}

TEST(BenchExternal, EveryOutcomeOfACommandIsARowAndTheSweepGoesOn) {
  ScratchDir dir;
  // commands start in the spec's folder, so the example script is found by its name
  dir.write("cycle_following.py", readText(kExample + "/cycle_following.py"));
  const std::string spec = dir.write("spec.json", R"({
    "name": "external", "family": "lattice", "base_seed": 5,
    "planners": [
      {"planner": "single"},
      {"label": "py-cycles", "command": ["python3", "cycle_following.py"]},
      {"label": "garbage", "command": ["sh", "-c", "cat >/dev/null; echo not json"]},
      {"label": "fails", "command": ["sh", "-c", "echo out of ideas >&2; exit 3"]},
      {"label": "sleeper", "command": ["sleep", "60"]},
      {"label": "invalid", "command": ["sh", "-c", "echo '{\"type\": \"lattice-plan\", \"operations\": []}'"]},
      {"label": "liar", "command": ["sh", "-c", "python3 cycle_following.py | sed 's/\"status\"/\"cost\": {\"operations\": 1, \"distance\": 1, \"total\": 2}, \"status\"/'"]},
      {"label": "env", "command": ["sh", "-c", "echo \"$REARRANGE_FAMILY $REARRANGE_TIME_LIMIT $REARRANGE_SEED\" >&2; exit 9"]},
      {"label": "missing", "command": ["no-such-planner-program"]}],
    "dimensions": [1], "n": [8], "buffers": [1], "costs": [[1, 1]],
    "instances": 1, "time_limit_s": [1], "kill_grace_s": 1, "runs": 1})");
  const std::string log = dir.file("log.jsonl");
  const CliResult r = runCli("bench " + spec + " -o " + log);
  EXPECT_EQ(r.exit_code, 1) << r.err;  // some runs failed, as they should
  const auto rows = rowsByPlanner(log);
  ASSERT_EQ(rows.size(), 9u);

  const Json& py = rows.at("py-cycles");
  EXPECT_EQ(py["status"], "solved");
  EXPECT_TRUE(py["valid"].get<bool>()) << py["verdict"];
  EXPECT_EQ(py["planner_name"], "command");
  EXPECT_EQ(py["command"], Json::array({"python3", "cycle_following.py"}));
  // single-buffer cycle following is what `single` does on a 1D lattice without switching
  EXPECT_GE(py["cost"].get<double>(), rows.at("single")["cost"].get<double>());

  EXPECT_EQ(rows.at("garbage")["status"], "error");
  EXPECT_NE(rows.at("garbage")["message"].get<std::string>().find("not valid JSON"), std::string::npos);
  EXPECT_EQ(rows.at("fails")["status"], "error");
  EXPECT_NE(rows.at("fails")["message"].get<std::string>().find("exited with status 3; its stderr ends: out of ideas"),
            std::string::npos)
      << rows.at("fails")["message"];
  const Json& sleeper = rows.at("sleeper");
  EXPECT_EQ(sleeper["status"], "killed");
  EXPECT_GE(sleeper["planning_time_s"].get<double>(), 3.0);  // 2 x 1 s + 1 s grace
  EXPECT_LT(sleeper["planning_time_s"].get<double>(), 20.0);
  const Json& invalid = rows.at("invalid");
  EXPECT_EQ(invalid["status"], "solved");
  EXPECT_FALSE(invalid["valid"].get<bool>());
  EXPECT_NE(invalid["verdict"].get<std::string>().find("final arrangement"), std::string::npos) << invalid;
  EXPECT_NE(rows.at("liar")["verdict"].get<std::string>().find("cost mismatch: planner 2"), std::string::npos)
      << rows.at("liar")["verdict"];
  EXPECT_NE(rows.at("env")["message"].get<std::string>().find("lattice 1.0 " + rows.at("env")["seed"].dump()),
            std::string::npos)
      << rows.at("env")["message"];
  EXPECT_EQ(rows.at("missing")["status"], "error");
  EXPECT_NE(rows.at("missing")["message"].get<std::string>().find("cannot run 'no-such-planner-program'"),
            std::string::npos);
}

TEST(BenchExternal, ATabletopCommandIsValidatedLikeABuiltInPlanner) {
  ScratchDir dir;
  // our own program, run as if it were someone else's: the instance from stdin, the seed from
  // the environment
  const std::string cmd = std::string("f=$(mktemp); cat > \"$f\"; ") + REARRANGE_CLI +
                          " plan \"$f\" --planner trlb --seed \"$REARRANGE_SEED\" 2>/dev/null; rm -f \"$f\"";
  Json spec = Json::parse(R"({"name": "tt-external", "family": "tabletop", "base_seed": 2,
    "planners": [{"planner": "trlb"}], "robots": ["stationary", "mobile"], "n": [6],
    "density": [0.3], "instances": 2, "time_limit_s": [5], "runs": 1})");
  spec["planners"].push_back({{"label", "trlb-outside"}, {"command", {"sh", "-c", cmd}}});
  const std::string log = dir.file("log.jsonl");
  const CliResult r = runCli("bench " + dir.write("spec.json", spec.dump()) + " -o " + log);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  int rows = 0, outside = 0;
  while (std::getline(in, line)) {
    const Json row = Json::parse(line);
    ++rows;
    EXPECT_EQ(row["status"], "solved") << row["key"] << " " << row["message"];
    EXPECT_TRUE(row["valid"].get<bool>()) << row["key"] << " " << row["verdict"];
    outside += row["planner"] == "trlb-outside";
  }
  EXPECT_EQ(outside, 4);
  EXPECT_EQ(rows, 8);
}

TEST(BenchExternal, SpecFieldsOfACommandAreChecked) {
  ScratchDir dir;
  const auto bad = [&](const std::string& planner, const std::string& fragment) {
    const std::string spec = dir.write("spec.json", R"({"name": "x", "family": "lattice",
      "planners": [)" + planner + R"(], "dimensions": [1], "n": [4], "buffers": [1],
      "costs": [[1, 1]], "instances": 1, "time_limit_s": [1]})");
    const CliResult r = runCli("bench " + spec + " --check");
    EXPECT_EQ(r.exit_code, 2) << planner;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << planner << "\n" << r.err;
  };
  bad(R"({"label": "a", "command": []})", "planners[0].command: must name a program");
  bad(R"({"label": "a", "command": [3]})", "planners[0].command[0]: must be a string");
  bad(R"({"command": ["true"]})", "planners[0].label: is missing");
  bad(R"({"label": "a", "planner": "dp", "command": ["true"]})", "not both");
  bad(R"({"label": "a", "command": ["true"], "options": {"x": 1}})", "takes its options in its arguments");
}

// `plan --command` and `lattice plan --command`: the same protocol for one instance.
TEST(BenchExternal, PlanCommandRunsOneInstanceThroughTheValidator) {
  ScratchDir dir;
  const std::string scenes = REARRANGE_SCENES;
  const std::string lat = scenes + "/lattice/fig3-1x8.json", swap4 = scenes + "/swap4.json";
  CliResult r = runCli("lattice plan " + lat + " --command 'python3 " + kExample +
                       "/cycle_following.py' -o " + dir.file("lp.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(runCli("lattice validate " + lat + " " + dir.file("lp.json")).exit_code, 0);
  r = runCli("plan " + swap4 + " --command 'cat " + scenes + "/swap4.plan.json' -o " + dir.file("tp.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("command: solved, valid, cost"), std::string::npos) << r.err;
  r = runCli("plan " + swap4 + " --command 'echo garbage' -o " + dir.file("garbage.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("garbage.json")));
  const std::string empty = dir.write("empty-plan.json", R"({"type": "tabletop-plan", "actions": []})");
  r = runCli("plan " + swap4 + " --command 'cat " + empty + "' -o " + dir.file("empty.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("INVALID"), std::string::npos) << r.err;
  r = runCli("plan " + swap4 + " --planner trlb --command true");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--command: an external planner replaces --planner"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace rearrange::testing
