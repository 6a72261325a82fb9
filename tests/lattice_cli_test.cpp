// The `rearrange lattice` subcommands: exit codes, outputs, no output file on bad input, scenes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "rearrange/common/json_reader.h"

namespace {

struct Result {
  int code = -1;
  std::string out;
};

// Runs the CLI with `args` (shell words); stdout captured, stderr to `err`.
Result cli(const std::string& args, const std::string& err = "/dev/null") {
  const std::string cmd = std::string("'") + REARRANGE_CLI + "' " + args + " 2>" + err;
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string scene(const std::string& name) { return std::string(REARRANGE_SCENES) + "/lattice/" + name; }

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class LatticeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/lattice-cli-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return file(name);
  }
  std::string dir_;
};

TEST_F(LatticeCli, ScriptedScenePlanValidates) {
  const Result r = cli("lattice validate '" + scene("fig3-1x8.json") + "' '" + scene("fig3-1x8.plan.json") + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  const rearrange::Json j = rearrange::Json::parse(r.out);
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["operations"], 11);
  EXPECT_EQ(j["cost"]["operations"], 11);
  EXPECT_DOUBLE_EQ(j["cost"]["distance"].get<double>(), 14.0);
  EXPECT_DOUBLE_EQ(j["cost"]["total"].get<double>(), 25.0);
  EXPECT_EQ(j["reason"], "");
}

TEST_F(LatticeCli, InvalidPlanExitsOne) {
  const std::string plan = write("bad.json", R"({"type": "lattice-plan", "operations": [{"cell": 1, "pick": 3, "place": null}]})");
  const Result r = cli("lattice validate '" + scene("fig3-1x8.json") + "' '" + plan + "'");
  EXPECT_EQ(r.code, 1);
  const rearrange::Json j = rearrange::Json::parse(r.out);
  EXPECT_EQ(j["valid"], false);
  EXPECT_EQ(j["violation"], "pick_not_in_cell");
  EXPECT_EQ(j["operation_index"], 0);
  EXPECT_TRUE(j["cost"].is_null());
}

TEST_F(LatticeCli, GenerateIsDeterministicAndValid) {
  ASSERT_EQ(cli("lattice generate --shape 3x4 --buffers 2 --seed 9 -o '" + file("a.json") + "'").code, 0);
  ASSERT_EQ(cli("lattice generate --shape 3x4 --buffers 2 --seed 9 -o '" + file("b.json") + "'").code, 0);
  EXPECT_EQ(slurp(file("a.json")), slurp(file("b.json")));
  const Result stdout_copy = cli("lattice generate --shape 3x4 --buffers 2 --seed 9");
  EXPECT_EQ(stdout_copy.out, slurp(file("a.json")));
  EXPECT_NE(cli("lattice generate --shape 3x4 --buffers 2 --seed 10").out, stdout_copy.out);
  const rearrange::Json j = rearrange::Json::parse(slurp(file("a.json")));
  EXPECT_EQ(j["shape"], rearrange::Json::array({3, 4}));
  EXPECT_EQ(j["buffers"], 2);
}

TEST_F(LatticeCli, PlanSolvesAndValidates) {
  for (const char* planner : {"single", "sweep"}) {
    const std::string out = file(std::string(planner) + ".json");
    ASSERT_EQ(cli("lattice plan '" + scene("ref-4x4.json") + "' --planner " + planner + " --seed 3 -o '" + out + "'").code, 0);
    const Result v = cli("lattice validate '" + scene("ref-4x4.json") + "' '" + out + "'");
    ASSERT_EQ(v.code, 0) << v.out;
    const rearrange::Json plan = rearrange::Json::parse(slurp(out));
    const rearrange::Json check = rearrange::Json::parse(v.out);
    EXPECT_EQ(plan["cost"], check["cost"]);
    EXPECT_EQ(plan["stats"]["seed"], 3);
    EXPECT_EQ(plan["planner"], planner);
  }
  const Result list = cli("lattice plan --planner list");
  EXPECT_EQ(list.code, 0);
  EXPECT_NE(list.out.find("single"), std::string::npos);
  EXPECT_NE(list.out.find("sweep"), std::string::npos);
}

TEST_F(LatticeCli, AnalyzePrintsStructure) {
  const Result r = cli("lattice analyze '" + scene("fig3-1x8.json") + "'");
  ASSERT_EQ(r.code, 0);
  const rearrange::Json j = rearrange::Json::parse(r.out);
  EXPECT_EQ(j["n_star"], 11);
  EXPECT_DOUBLE_EQ(j["d_star_1"].get<double>(), 16.0);
  EXPECT_EQ(j["uncovered_length"], 1);
  EXPECT_EQ(j["groups"].size(), 2u);
  EXPECT_EQ(j["cycles"][1], rearrange::Json::array({4, 5, 7}));
  const rearrange::Json k = rearrange::Json::parse(cli("lattice analyze '" + scene("ref-4x4.json") + "'").out);
  EXPECT_EQ(k["n_star"], 18);
  EXPECT_TRUE(k["d_star_1"].is_null());
}

TEST_F(LatticeCli, HelpEverywhere) {
  for (const char* sub : {"", "generate ", "validate ", "plan ", "analyze "}) {
    const Result r = cli(std::string("lattice ") + sub + "--help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("rearrange lattice"), std::string::npos) << sub;
  }
}

TEST_F(LatticeCli, BadInputExitsTwoWithoutOutputFile) {
  const std::string good = scene("fig3-1x8.json");
  const std::string inst_text = slurp(good);
  const auto variant = [&](const std::string& from, const std::string& to) {
    std::string t = inst_text;
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) t.replace(pos, from.size(), to);
    return t;
  };
  struct Case {
    std::string name, text, field;
  };
  const std::vector<Case> cases = {
      {"dup", variant("[2, 3, 1, 5, 7, 8, 4, 6]", "[2, 3, 1, 5, 3, 8, 4, 6]"), "start: not a permutation"},
      {"type", variant("\"buffers\": 2", "\"buffers\": \"2\""), "buffers: must be an integer"},
      {"unknown", variant("\"buffers\": 2", "\"buffers\": 2, \"colour\": 1"), "colour: unknown field"},
      {"nan", variant("\"travel_cost\": 1.0", "\"travel_cost\": NaN"), "not valid JSON"},
      {"inf", variant("\"travel_cost\": 1.0", "\"travel_cost\": 1e999"), "not valid JSON"},
      {"missing", variant("\"buffers\": 2,", ""), "buffers: is missing"},
      {"shape", variant("[1, 8]", "[1, 0]"), "shape[1]"},
  };
  for (const Case& c : cases) {
    const std::string in = write(c.name + ".json", c.text);
    const std::string out = file(c.name + ".plan.json");
    const std::string err = file(c.name + ".err");
    EXPECT_EQ(cli("lattice plan '" + in + "' --planner single -o '" + out + "'", err).code, 2) << c.name;
    EXPECT_FALSE(exists(out)) << c.name;
    EXPECT_NE(slurp(err).find(c.field), std::string::npos) << c.name << ": " << slurp(err);
    EXPECT_EQ(cli("lattice validate '" + in + "' '" + scene("fig3-1x8.plan.json") + "'").code, 2) << c.name;
    EXPECT_EQ(cli("lattice analyze '" + in + "'").code, 2) << c.name;
  }
  // bad plans and bad flags
  const std::string plan = write("p.json", R"({"type": "lattice-plan", "operations": [{"cell": 1, "pick": "2", "place": null}]})");
  EXPECT_EQ(cli("lattice validate '" + good + "' '" + plan + "'", file("p.err")).code, 2);
  EXPECT_NE(slurp(file("p.err")).find("operations[0].pick"), std::string::npos);
  EXPECT_EQ(cli("lattice generate --shape 0x3 -o '" + file("g.json") + "'").code, 2);
  EXPECT_EQ(cli("lattice generate --shape 2.5x3 -o '" + file("g.json") + "'").code, 2);
  EXPECT_EQ(cli("lattice generate --shape 5000x5000 -o '" + file("g.json") + "'").code, 2);
  EXPECT_EQ(cli("lattice generate --shape 2x3 --buffers 0 -o '" + file("g.json") + "'").code, 2);
  EXPECT_FALSE(exists(file("g.json")));
  EXPECT_EQ(cli("lattice plan '" + good + "' --planner nope -o '" + file("n.json") + "'").code, 2);
  EXPECT_FALSE(exists(file("n.json")));
  EXPECT_EQ(cli("lattice plan '" + good + "' --planner single --time-limit -1").code, 2);
  EXPECT_EQ(cli("lattice frobnicate").code, 2);
  EXPECT_EQ(cli("lattice").code, 2);
}

}  // namespace
