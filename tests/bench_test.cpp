// `rearrange bench`: strict specs, logs (header, typed rows, validator verdicts), seeds that
// depend on what a run is rather than when it runs, resume after a torn write, and shards whose
// merge equals the unsharded sweep. Lattice specs under iteration budgets keep it fast and
// deterministic; the smoke size of every spec in scenes/experiments runs too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <set>
#include <nlohmann/json.hpp>

#include "rearrange/bench/sweep.h"
#include "support/cli_runner.h"

namespace rearrange::testing {
namespace {

using Json = nlohmann::ordered_json;

std::vector<Json> readLines(const std::string& path) {
  std::vector<Json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) out.push_back(Json::parse(line));
  return out;
}

std::vector<Json> rowsOf(const std::string& path) {
  std::vector<Json> lines = readLines(path);
  if (!lines.empty()) lines.erase(lines.begin());
  return lines;
}

// A row without what measures time or memory.
Json untimed(Json row) {
  for (const char* f :
       {"time_to_first_s", "time_to_best_s", "planning_time_s", "trace_s", "peak_rss_mib"})
    row.erase(f);
  return row;
}

// The rows of a log whose run did not end with a valid plan, for a failure message.
std::string failedRows(const std::string& path) {
  std::string out;
  for (const Json& row : rowsOf(path))
    if (row.value("status", "") != "solved" || row.value("valid", false) != true)
      out += row.dump() + "\n";
  return out;
}

std::map<std::string, Json> untimedByKey(const std::vector<Json>& rows) {
  std::map<std::string, Json> out;
  for (const Json& r : rows) out[r["key"].get<std::string>()] = untimed(r);
  return out;
}

// 1D lattices, three planners, two buffer counts, three instances: 36 runs in well under a second.
Json latticeSpec() {
  return Json::parse(R"({
    "name": "test-lattice", "family": "lattice", "base_seed": 11,
    "planners": [{"planner": "single"}, {"label": "DP", "planner": "dp"},
                 {"label": "MCTS", "planner": "mcts", "options": {"max_iterations": 40}}],
    "dimensions": [1], "n": [6, 9], "buffers": [2, 3], "costs": [[1, 1]],
    "instances": 3, "time_limit_s": [20], "iterations": 40, "runs": 1,
    "sizes": {"tiny": {"n": [6], "instances": 1}}
  })");
}

std::string writeSpec(const ScratchDir& dir, const std::string& name, const Json& spec) {
  return dir.write(name, spec.dump(2));
}

TEST(BenchSpec, StrictFieldsNameTheProblem) {
  ScratchDir dir;
  struct Case {
    const char* field;
    Json value;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"familly", "lattice", "familly: unknown field"},
      {"family", "lattices", "family: must be tabletop or lattice"},
      {"n", Json::array(), "n: must not be empty"},
      {"n", Json::array({6, 6}), "n[1]: appears twice (also n[0]), got 6"},
      {"costs", Json::array({Json::array({1, 1}), Json::array({1.0, 1.0})}), "costs[1]: appears twice (also costs[0])"},
      {"buffers", Json::array({0}), "buffers[0]: must be an integer in [1, 64]"},
      {"costs", Json::array({Json::array({1})}), "costs[0]: must have 2 elements"},
      {"time_limit_s", Json::array({-1}), "time_limit_s[0]: must be positive"},
      {"planners", Json::parse(R"([{"planner": "dpp"}])"),
       "planners[0].planner: unknown planner 'dpp'"},
      {"planners", Json::parse(R"([{"planner": "dp", "options": {"memory_budget": 1}}])"),
       "planners[0].options: "},
      {"planners", Json::parse(R"([{"planner": "dp"}, {"planner": "dp"}])"),
       "planners[1].label: must be unique"},
      {"density", Json::array({0.2}), "density: unknown field"},
  };
  for (const Case& c : cases) {
    Json spec = latticeSpec();
    spec[c.field] = c.value;
    const std::string path = writeSpec(dir, "bad.json", spec);
    const CliResult r = runCli("bench " + path + " -o " + dir.file("log.jsonl"));
    EXPECT_EQ(r.exit_code, 2) << c.field;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.field << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("log.jsonl"))) << c.field;
  }
  const std::string path = writeSpec(dir, "spec.json", latticeSpec());
  const CliResult size = runCli("bench " + path + " --size huge");
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.err.find("--size: the spec has no size 'huge' (sizes: tiny)"), std::string::npos)
      << size.err;
  const CliResult shard = runCli("bench " + path + " --shard 4/3");
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.err.find("--shard: must be I/N"), std::string::npos) << shard.err;
}

TEST(BenchLog, HeaderAndTypedRowsEachCheckedByTheValidator) {
  ScratchDir dir;
  const std::string spec = writeSpec(dir, "spec.json", latticeSpec());
  const CliResult r = runCli("bench " + spec + " -o " + dir.file("log.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "no progress when stderr is not a terminal: " << r.err;
  const std::vector<Json> lines = readLines(dir.file("log.jsonl"));
  ASSERT_EQ(lines.size(), 1u + 36u);
  const Json& h = lines[0];
  EXPECT_EQ(h["type"], "header");
  EXPECT_EQ(h["format"], "rearrange-bench/1");
  for (const char* f : {"version", "git_commit", "host", "cpu", "started"})
    EXPECT_FALSE(h[f].get<std::string>().empty()) << f;
  EXPECT_EQ(h["base_seed"], 11);
  EXPECT_EQ(h["limits"]["iterations"], 40);
  EXPECT_EQ(h["runs_total"], 36);
  EXPECT_FALSE(h["spec"].contains("sizes"));
  std::set<std::string> keys;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const Json& row = lines[i];
    EXPECT_EQ(row["index"], i - 1);
    EXPECT_TRUE(keys.insert(row["key"].get<std::string>()).second);
    EXPECT_EQ(row["status"], "solved") << row["key"];
    EXPECT_TRUE(row["valid"].get<bool>()) << row["verdict"];
    EXPECT_EQ(row["verdict"], "valid");
    EXPECT_TRUE(row["cost"].is_number());
    EXPECT_TRUE(row["actions"].is_number_integer());
    EXPECT_TRUE(row["distance"].is_number());
    EXPECT_GE(row["cost"].get<double>() + 1e-9, row["lower_bound"].get<double>());
    EXPECT_GT(row["peak_rss_mib"].get<double>(), 0);  // the child's own, from wait4
    EXPECT_TRUE(row["time_to_first_s"].is_number());
    EXPECT_TRUE(row["seed"].is_number_unsigned());
  }
  // the same instance for every planner and buffer count: single's plan ignores k
  std::map<std::string, double> single;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (lines[i]["planner"] == "single") {
      const std::string inst = lines[i]["n"].dump() + "/" + lines[i]["instance"].dump();
      if (single.count(inst)) {
        EXPECT_EQ(single[inst], lines[i]["distance"].get<double>());
      }
      single[inst] = lines[i]["distance"].get<double>();
    }
  EXPECT_EQ(single.size(), 6u);
}

TEST(BenchLog, SeedsDependOnTheRunNotOnItsPositionInTheSweep) {
  ScratchDir dir;
  Json full = latticeSpec();
  Json part = latticeSpec();
  part["n"] = Json::array({9});
  part["planners"] = Json::array({full["planners"][2], full["planners"][0]});  // other order
  ASSERT_EQ(runCli("bench " + writeSpec(dir, "full.json", full) + " -o " + dir.file("full.jsonl"))
                .exit_code,
            0);
  ASSERT_EQ(runCli("bench " + writeSpec(dir, "part.json", part) + " -o " + dir.file("part.jsonl"))
                .exit_code,
            0);
  const auto all = untimedByKey(rowsOf(dir.file("full.jsonl")));
  const auto some = untimedByKey(rowsOf(dir.file("part.jsonl")));
  ASSERT_EQ(some.size(), 12u);
  for (auto [key, row] : some) {
    ASSERT_TRUE(all.count(key)) << key;
    Json expected = all.at(key);
    expected.erase("index");
    row.erase("index");
    EXPECT_EQ(row, expected) << key;
  }
}

TEST(BenchShards, MergedShardsEqualTheUnshardedSweep) {
  ScratchDir dir;
  const std::string spec = writeSpec(dir, "spec.json", latticeSpec());
  ASSERT_EQ(runCli("bench " + spec + " -o " + dir.file("all.jsonl")).exit_code, 0);
  std::string logs;
  std::size_t rows = 0;
  for (int i = 1; i <= 3; ++i) {
    const std::string log = dir.file("shard" + std::to_string(i) + ".jsonl");
    ASSERT_EQ(runCli("bench " + spec + " --shard " + std::to_string(i) + "/3 -o " + log).exit_code,
              0);
    rows += rowsOf(log).size();
    logs += " " + log;
  }
  EXPECT_EQ(rows, 36u);  // a partition
  // an incomplete merge says so
  const CliResult partial =
      runCli("bench merge " + dir.file("shard1.jsonl") + " -o " + dir.file("part.jsonl"));
  EXPECT_EQ(partial.exit_code, 1);
  EXPECT_NE(partial.err.find("24 of 36 runs are in no log"), std::string::npos) << partial.err;
  const CliResult merge = runCli("bench merge" + logs + " -o " + dir.file("merged.jsonl"));
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  const std::vector<Json> merged = rowsOf(dir.file("merged.jsonl")),
                          all = rowsOf(dir.file("all.jsonl"));
  ASSERT_EQ(merged.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(untimed(merged[i]), untimed(all[i])) << i;
  // logs of another sweep do not merge
  Json other = latticeSpec();
  other["base_seed"] = 12;
  ASSERT_EQ(runCli("bench " + writeSpec(dir, "other.json", other) + " --size tiny -o " +
                   dir.file("o.jsonl"))
                .exit_code,
            0);
  const CliResult mixed = runCli("bench merge " + dir.file("shard1.jsonl") + " " +
                                 dir.file("o.jsonl") + " -o " + dir.file("mixed.jsonl"));
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("differs"), std::string::npos) << mixed.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("mixed.jsonl")));
}

// A parallel sweep forks every child from the one thread it runs on: fork() beside other
// threads can leave a child waiting forever on a lock one of them held (under ASan a child of
// a threaded sweep hung on the allocator's lock until it was killed).
TEST(BenchJobs, EveryChildIsForkedFromTheSweepsOnlyThread) {
  ScratchDir dir;
  const bench::Spec spec = bench::readSpec(writeSpec(dir, "spec.json", latticeSpec()), "");
  std::ostringstream stream, messages;
  bench::SweepDef def;
  def.jobs = 4;
  def.stream = &stream;
  def.messages = &messages;
  std::size_t most_threads = 0;
  def.on_run = [&](const bench::RunDef&, const Json&, const bench::SweepResult&) {
    std::size_t threads = 0;
    for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) {
      (void)entry;
      ++threads;
    }
    most_threads = std::max(most_threads, threads);
  };
  const bench::SweepResult result = bench::runSweep(spec, def);
  EXPECT_EQ(result.ran, 36u);
  EXPECT_EQ(result.failed, 0u);
  EXPECT_EQ(most_threads, 1u);
  const std::string log = stream.str();
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 37);  // header + rows
}

// --jobs N runs N runs at once: the log holds the same rows as one job's (in the order they
// finished), its header records the jobs, the cores and the load, and more jobs than cores warn.
TEST(BenchJobs, ParallelSweepLogsTheRowsOfOneJob) {
  ScratchDir dir;
  const std::string spec = writeSpec(dir, "spec.json", latticeSpec());
  ASSERT_EQ(runCli("bench " + spec + " -o " + dir.file("one.jsonl")).exit_code, 0);
  const CliResult four = runCli("bench " + spec + " --jobs 4 -o " + dir.file("four.jsonl"));
  ASSERT_EQ(four.exit_code, 0) << four.err << failedRows(dir.file("four.jsonl"));
  const std::vector<Json> one = rowsOf(dir.file("one.jsonl")), par = rowsOf(dir.file("four.jsonl"));
  EXPECT_EQ(par.size(), 36u);
  EXPECT_EQ(untimedByKey(par), untimedByKey(one));
  const Json header = readLines(dir.file("four.jsonl")).front();
  EXPECT_EQ(header["jobs"], 4);
  EXPECT_GE(header["cores"].get<int>(), 1);
  EXPECT_TRUE(header["load_average"].is_array() || header["load_average"].is_null());
  if (header["cores"].get<int>() < 4) {
    EXPECT_NE(four.err.find("warning: 4 jobs on"), std::string::npos) << four.err;
  }
  // two jobs: the same rows as one, timing fields aside
  const CliResult two = runCli("bench " + spec + " --jobs 2 -o " + dir.file("two.jsonl"));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(untimedByKey(rowsOf(dir.file("two.jsonl"))), untimedByKey(one));
  EXPECT_EQ(readLines(dir.file("two.jsonl")).front()["jobs"], 2);
  // a parallel log resumes (nothing left to run) and merges like any other
  ASSERT_EQ(runCli("bench " + spec + " --jobs 2 -o " + dir.file("four.jsonl")).exit_code, 0);
  EXPECT_EQ(rowsOf(dir.file("four.jsonl")).size(), 36u);
  const CliResult merge = runCli("bench merge " + dir.file("four.jsonl") + " -o " + dir.file("merged.jsonl"));
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  const std::vector<Json> merged = rowsOf(dir.file("merged.jsonl"));
  ASSERT_EQ(merged.size(), one.size());
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(untimed(merged[i]), untimed(one[i])) << i;
  EXPECT_EQ(runCli("bench " + spec + " --jobs 0").exit_code, 2);
}

TEST(BenchResume, ATornLogResumesToTheFullSweep) {
  ScratchDir dir;
  const std::string spec = writeSpec(dir, "spec.json", latticeSpec());
  ASSERT_EQ(runCli("bench " + spec + " -o " + dir.file("all.jsonl")).exit_code, 0);
  // keep the header and 10 rows, then half of the 11th: a write cut by a kill
  std::ifstream in(dir.file("all.jsonl"));
  std::string text, line;
  for (int i = 0; i < 11 && std::getline(in, line); ++i) text += line + "\n";
  std::getline(in, line);
  text += line.substr(0, line.size() / 2);
  dir.write("resumed.jsonl", text);
  const CliResult r = runCli("bench " + spec + " -o " + dir.file("resumed.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("dropped a torn last line"), std::string::npos) << r.err;
  const std::vector<Json> resumed = rowsOf(dir.file("resumed.jsonl")),
                          all = rowsOf(dir.file("all.jsonl"));
  ASSERT_EQ(resumed.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(untimed(resumed[i]), untimed(all[i])) << i;
  // the first ten rows were kept, not rerun
  EXPECT_EQ(resumed[3]["planning_time_s"], all[3]["planning_time_s"]);
  // a finished log resumes to itself; a log of another sweep is refused
  ASSERT_EQ(runCli("bench " + spec + " -o " + dir.file("resumed.jsonl")).exit_code, 0);
  EXPECT_EQ(rowsOf(dir.file("resumed.jsonl")).size(), all.size());
  const CliResult other = runCli("bench " + spec + " --size tiny -o " + dir.file("resumed.jsonl"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("is a log of another sweep"), std::string::npos) << other.err;
}

// Public-suite pairs (a, a+1): the row's plan is what `rearrange plan` makes of the imported pair
// with the row's seed.
TEST(BenchSpec, PublicSuitePairsAreTheImportedInstances) {
  const std::string suite = std::string(REARRANGE_SHARED_DATA) + "/trlb-disks";
  if (!std::filesystem::exists(suite + "/D=0.2/n=10"))
    GTEST_SKIP() << "no public suite at " << suite;
  ScratchDir dir;
  Json spec =
      Json::parse(R"({"name": "suite", "family": "tabletop", "planners": [{"planner": "trlb"}],
    "robots": ["mobile"], "n": [10], "density": [0.2], "time_limit_s": [10]})");
  spec["instances"] = {{"suite", suite}, {"pairs", 2}};
  const std::string log = dir.file("log.jsonl");
  ASSERT_EQ(runCli("bench " + writeSpec(dir, "spec.json", spec) + " -o " + log).exit_code, 0);
  const std::vector<Json> rows = rowsOf(log);
  ASSERT_EQ(rows.size(), 2u);
  const Json& second = rows[1];  // pair (1, 2)
  const std::string pair =
      suite + "/D=0.2/n=10/1_10_0.2.json " + suite + "/D=0.2/n=10/2_10_0.2.json";
  ASSERT_EQ(runCli("import-trlb " + pair + " --robot mobile -o " + dir.file("inst.json")).exit_code,
            0);
  ASSERT_EQ(runCli("plan " + dir.file("inst.json") + " --planner trlb --time-limit 10 --seed " +
                   second["seed"].dump() + " -o " + dir.file("plan.json"))
                .exit_code,
            0);
  const Json plan = Json::parse(readText(dir.file("plan.json")));
  EXPECT_TRUE(second["valid"].get<bool>());
  EXPECT_NEAR(second["cost"].get<double>(), plan["cost"]["total"].get<double>(), 1e-9);
  EXPECT_EQ(second["actions"], plan["actions"].size());
}

// A reach axis (mobile robots, instance units) on a table of the spec's size: the same
// arrangement for every reach, the reach in the key and the row; a planner with "stands":
// "optimal" plans without the reach and gets the optimal stands, costing what `plan
// --optimize-stands` does with the same seed. Without reach the rows have no reach at all.
TEST(BenchSpec, ReachAxisAndOptimalStands) {
  ScratchDir dir;
  const Json spec = Json::parse(R"({"name": "reach", "family": "tabletop", "base_seed": 3,
    "planners": [{"planner": "trlb"}, {"label": "TRLB + stands", "planner": "trlb", "stands": "optimal"}],
    "robots": ["mobile"], "table": [2, 1], "reach": [0.6, 0.8], "n": [6], "density": [0.2],
    "instances": 2, "time_limit_s": [10]})");
  const std::string log = dir.file("log.jsonl");
  const CliResult run = runCli("bench " + writeSpec(dir, "spec.json", spec) + " -o " + log);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<Json> rows = rowsOf(log);
  ASSERT_EQ(rows.size(), 8u);
  std::map<std::string, std::set<std::uint64_t>> seeds_by_instance;
  for (const Json& row : rows) {
    EXPECT_TRUE(row["valid"].get<bool>()) << row.dump();
    const double reach = row["reach"].get<double>();
    EXPECT_NE(row["key"].get<std::string>().find("/R=" + Json(reach).dump() + "/"),
              std::string::npos)
        << row["key"];
    seeds_by_instance[row["instance"].dump()].insert(row["instance_seed"].get<std::uint64_t>());
  }
  for (const auto& [instance, seeds] : seeds_by_instance) EXPECT_EQ(seeds.size(), 1u) << instance;
  // the fitted row of instance 1 at reach 0.6, replayed through the CLI
  const Json* fitted = nullptr;
  for (const Json& row : rows)
    if (row["planner"] == "TRLB + stands" && row["instance"] == 1 && row["reach"] == 0.6)
      fitted = &row;
  ASSERT_NE(fitted, nullptr);
  ASSERT_EQ(
      runCli("generate --objects 6 --density 0.2 --robot mobile --table 2,1 --reach 0.6 --seed " +
             (*fitted)["instance_seed"].dump() + " -o " + dir.file("inst.json"))
          .exit_code,
      0);
  ASSERT_EQ(runCli("plan " + dir.file("inst.json") +
                   " --planner trlb --time-limit 10 --optimize-stands --seed " +
                   (*fitted)["seed"].dump() + " -o " + dir.file("plan.json"))
                .exit_code,
            0);
  const Json plan = Json::parse(readText(dir.file("plan.json")));
  EXPECT_NEAR((*fitted)["cost"].get<double>(), plan["cost"]["total"].get<double>(), 1e-9);
  EXPECT_EQ((*fitted)["actions"], plan["actions"].size());

  // bad fields name themselves; no log
  struct Case {
    const char* field;
    Json value;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"robots", Json::array({"mobile", "stationary"}),
       "reach: is the mobile robot's; robots has stationary"},
      {"table", Json::array({2, 0}), "table: must be [width, height], both in (0, 1000]"},
      {"reach", Json::array({0}), "reach[0]: must be positive"},
      {"planners", Json::parse(R"([{"planner": "trlb", "stands": "best"}])"),
       "planners[0].stands: must be \"optimal\""},
  };
  for (const Case& c : cases) {
    Json bad = spec;
    bad[c.field] = c.value;
    const CliResult r =
        runCli("bench " + writeSpec(dir, "bad.json", bad) + " -o " + dir.file("bad.jsonl"));
    EXPECT_EQ(r.exit_code, 2) << c.field;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.field << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.jsonl"))) << c.field;
  }
  Json no_reach = spec;
  no_reach.erase("reach");
  const CliResult r =
      runCli("bench " + writeSpec(dir, "bad.json", no_reach) + " -o " + dir.file("bad.jsonl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("planners[1].stands: needs the spec's reach"), std::string::npos) << r.err;
  no_reach["planners"] = Json::parse(R"([{"planner": "trlb"}])");
  ASSERT_EQ(
      runCli("bench " + writeSpec(dir, "plain.json", no_reach) + " -o " + dir.file("plain.jsonl"))
          .exit_code,
      0);
  for (const Json& row : rowsOf(dir.file("plain.jsonl"))) {
    EXPECT_FALSE(row.contains("reach")) << row.dump();
    EXPECT_EQ(row["key"].get<std::string>().find("/R="), std::string::npos) << row["key"];
  }
}

// A row's `optimal` is the plan's stats.optimal: true where the exact ORLA* proved its plan
// optimal (n = 4 takes milliseconds), null for a planner that does not say.
TEST(BenchLog, OptimalIsThePlansProof) {
  ScratchDir dir;
  const Json spec = Json::parse(R"({"name": "optimal", "family": "tabletop", "base_seed": 4,
    "planners": [{"planner": "orla", "options": {"allocation": "exact"}}, {"planner": "trlb"}],
    "robots": ["stationary", "mobile"], "n": [4], "density": [0.2], "instances": 2,
    "time_limit_s": [10]})");
  const std::string log = dir.file("log.jsonl");
  const CliResult run = runCli("bench " + writeSpec(dir, "spec.json", spec) + " -o " + log);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<Json> rows = rowsOf(log);
  ASSERT_EQ(rows.size(), 8u);
  for (const Json& row : rows) {
    ASSERT_TRUE(row.contains("optimal")) << row.dump();
    if (row["planner_name"] == "orla")
      EXPECT_EQ(row["optimal"], true) << row.dump();
    else
      EXPECT_TRUE(row["optimal"].is_null()) << row.dump();
  }
}

// Relative limits (Fig. 6 by reruns): the reference runs first; every other planner runs once per
// multiple with the multiple times the reference's mean planning time in its cell; a log cut
// after the reference's runs resumes to the same limits; relative specs refuse shards.
TEST(BenchSpec, RelativeLimitsRerunEachPlannerAtMultiplesOfTheReferencesMeanTime) {
  ScratchDir dir;
  const Json spec = Json::parse(R"({"name": "relative", "family": "tabletop", "base_seed": 5,
    "planners": [{"label": "ORLA*", "planner": "orla"}, {"planner": "itrlb"}, {"planner": "strap"}],
    "robots": ["stationary", "mobile"], "n": [5], "density": [0.2], "instances": 2,
    "time_limit_s": {"relative_to": "ORLA*", "multiples": [1, 4], "reference_s": 5}})");
  const std::string path = writeSpec(dir, "spec.json", spec), log = dir.file("log.jsonl");
  const CliResult run = runCli("bench " + path + " -o " + log);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<Json> rows = rowsOf(log);
  ASSERT_EQ(rows.size(),
            2u * 2u * (1 + 2 * 2));  // robots x instances x (reference + 2 planners x 2)
  std::map<std::string, std::pair<double, int>> ref;  // cell -> (sum of times, runs)
  std::size_t references = 0;
  for (const Json& row : rows) {
    EXPECT_TRUE(row["valid"].get<bool>()) << row.dump();
    if (row["planner"] != "ORLA*") continue;
    EXPECT_EQ(references, static_cast<std::size_t>(&row - rows.data()))
        << "the reference's runs come first";
    ++references;
    EXPECT_EQ(row["time_limit_s"], 5.0);
    EXPECT_FALSE(row.contains("time_multiple"));
    const std::string key = row["key"].get<std::string>();
    auto& [sum, count] = ref[key.substr(0, key.find("/i="))];
    sum += row["planning_time_s"].get<double>();
    ++count;
  }
  ASSERT_EQ(references, 4u);
  for (const Json& row : rows) {
    if (row["planner"] == "ORLA*") continue;
    const std::string key = row["key"].get<std::string>();
    const double m = row["time_multiple"].get<double>();
    EXPECT_NE(key.find("/t=x" + Json(m).dump() + "/"), std::string::npos) << key;
    const auto& [sum, count] = ref.at(key.substr(0, key.find("/i=")));
    EXPECT_NEAR(row["time_limit_s"].get<double>(), m * sum / count, 1e-12) << key;
  }

  // cut after the reference's runs and one other: the resume gives the others the same limits
  std::vector<std::string> lines;
  {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  {
    std::ofstream cut(log, std::ios::trunc);
    for (std::size_t i = 0; i < 1 + references + 1; ++i) cut << lines[i] << "\n";
  }
  ASSERT_EQ(runCli("bench " + path + " -o " + log).exit_code, 0);
  const std::map<std::string, Json> before = untimedByKey(rows), after = untimedByKey(rowsOf(log));
  ASSERT_EQ(after.size(), before.size());
  for (const auto& [key, row] : before) {
    ASSERT_TRUE(after.count(key)) << key;
    EXPECT_EQ(after.at(key)["time_limit_s"], row["time_limit_s"]) << key;
  }

  const CliResult shard = runCli("bench " + path + " --shard 1/2 -o " + dir.file("shard.jsonl"));
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.err.find("--shard: a spec with relative time limits"), std::string::npos)
      << shard.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("shard.jsonl")));
  const std::vector<std::pair<Json, std::string>> bad = {
      {Json::parse(R"({"relative_to": "TRLB", "multiples": [1], "reference_s": 5})"),
       "time_limit_s.relative_to: must be a planner's label"},
      {Json::parse(R"({"relative_to": "ORLA*", "multiples": [], "reference_s": 5})"),
       "time_limit_s.multiples: must not be empty"},
      {Json::parse(R"({"relative_to": "ORLA*", "multiples": [1]})"), "time_limit_s.reference_s"},
      {Json::parse(R"({"relative_to": "ORLA*", "multiples": [1], "reference_s": 5, "extra": 1})"),
       "time_limit_s.extra: unknown field"},
  };
  for (const auto& [limits, message] : bad) {
    Json b = spec;
    b["time_limit_s"] = limits;
    const CliResult r =
        runCli("bench " + writeSpec(dir, "bad.json", b) + " -o " + dir.file("bad.jsonl"));
    EXPECT_EQ(r.exit_code, 2) << limits.dump();
    EXPECT_NE(r.err.find(message), std::string::npos) << limits.dump() << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.jsonl")));
  }
}

// --reference LOG (relative limits in shards): the reference's runs and mean times come from the
// log of an earlier sweep of the same spec and size; the reference is not rerun, its rows are
// copied into the shards that hold them, and the shards' merge has every row of the whole sweep
// with the whole sweep's limits. A reference log that is another sweep's or lacks a reference
// run is refused (exit 2, nothing written).
TEST(BenchSpec, RelativeLimitsInShardsFromAReferenceLog) {
  ScratchDir dir;
  const Json spec = Json::parse(R"({"name": "relative", "family": "tabletop", "base_seed": 5,
    "planners": [{"label": "ORLA*", "planner": "orla"}, {"planner": "itrlb"}, {"planner": "strap"}],
    "robots": ["stationary", "mobile"], "n": [5], "density": [0.2], "instances": 2,
    "time_limit_s": {"relative_to": "ORLA*", "multiples": [1, 4], "reference_s": 5},
    "sizes": {"one": {"robots": ["mobile"]}}})");
  const std::string path = writeSpec(dir, "spec.json", spec), all = dir.file("all.jsonl");
  const CliResult whole = runCli("bench " + path + " -o " + all);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::vector<Json> all_rows = rowsOf(all);
  ASSERT_EQ(all_rows.size(), 20u);
  std::map<std::size_t, Json> by_index;
  for (const Json& row : all_rows) by_index[row["index"].get<std::size_t>()] = row;

  const CliResult check = runCli("bench " + path + " --reference " + all + " --shard 1/2 --check");
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_EQ(Json::parse(check.out), Json::parse(R"({"runs_total": 20, "runs_in_shard": 10})"));
  std::string logs;
  std::size_t rows = 0;
  for (int i = 1; i <= 2; ++i) {
    const std::string log = dir.file("shard" + std::to_string(i) + ".jsonl");
    const CliResult r = runCli("bench " + path + " --reference " + all + " --shard " +
                               std::to_string(i) + "/2 -o " + log);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<Json> lines = readLines(log);
    EXPECT_EQ(lines[0]["reference"], all);
    for (std::size_t k = 1; k < lines.size(); ++k) {
      const Json& row = lines[k];
      EXPECT_EQ(row["index"].get<std::size_t>() % 2, static_cast<std::size_t>(i - 1));
      // the reference's rows are the reference log's, timing and all: copied, not rerun
      if (row["planner"] == "ORLA*") {
        EXPECT_EQ(row, by_index.at(row["index"])) << row.dump();
      }
    }
    rows += lines.size() - 1;
    logs += " " + log;
  }
  EXPECT_EQ(rows, 20u);
  const CliResult merge = runCli("bench merge" + logs + " -o " + dir.file("merged.jsonl"));
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  const std::vector<Json> merged = rowsOf(dir.file("merged.jsonl"));
  ASSERT_EQ(merged.size(), all_rows.size());
  for (const Json& row : merged) {
    const Json& theirs = by_index.at(row["index"]);
    EXPECT_EQ(row["key"], theirs["key"]);
    EXPECT_EQ(row["seed"], theirs["seed"]);
    EXPECT_EQ(row["time_limit_s"], theirs["time_limit_s"]) << row["key"];  // the same mean times
    EXPECT_TRUE(row["valid"].get<bool>()) << row.dump();
  }

  // a shard log cut short resumes to the same rows; a resume under another reference is refused
  const std::string shard1 = dir.file("shard1.jsonl");
  const std::vector<Json> before = rowsOf(shard1);
  {
    std::vector<std::string> lines;
    std::ifstream in(shard1);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    in.close();
    std::ofstream cut(shard1, std::ios::trunc);
    for (std::size_t i = 0; i < 3; ++i) cut << lines[i] << "\n";
  }
  ASSERT_EQ(runCli("bench " + path + " --reference " + all + " --shard 1/2 -o " + shard1).exit_code,
            0);
  // (the others plan under time limits: their keys and limits are the same, their plans may not be)
  const std::map<std::string, Json> resumed = untimedByKey(rowsOf(shard1));
  ASSERT_EQ(resumed.size(), before.size());
  for (const Json& row : before) {
    const std::string key = row["key"].get<std::string>();
    ASSERT_TRUE(resumed.count(key)) << key;
    EXPECT_EQ(resumed.at(key)["time_limit_s"], row["time_limit_s"]) << key;
    if (row["planner"] == "ORLA*") {
      EXPECT_EQ(resumed.at(key), untimed(row)) << key;
    }
  }
  const std::string rerun = dir.file("rerun.jsonl");
  ASSERT_EQ(runCli("bench " + path + " -o " + rerun).exit_code, 0);  // other reference times
  const CliResult other_ref =
      runCli("bench " + path + " --reference " + rerun + " --shard 1/2 -o " + shard1);
  EXPECT_EQ(other_ref.exit_code, 2);
  EXPECT_NE(other_ref.err.find("differs from " + rerun + "'s (another reference)"),
            std::string::npos)
      << other_ref.err;

  // bad reference logs: exit 2, naming --reference and what is wrong, no log written
  std::vector<std::string> lines;
  {
    std::ifstream in(all);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  std::string without_one, first_reference, timeless;  // timeless: the mobile cell's times gone
  for (const std::string& line : lines) {
    Json j = Json::parse(line);
    if (j.value("planner", "") == "ORLA*" && j.value("robot", "") == "mobile")
      j.erase("planning_time_s");
    timeless += j.dump() + "\n";
    if (first_reference.empty() && j.value("planner", "") == "ORLA*") {
      first_reference = j["key"].get<std::string>();
      continue;
    }
    without_one += line + "\n";
  }
  ASSERT_EQ(runCli("bench " + path + " --size one -o " + dir.file("one.jsonl")).exit_code, 0);
  Json plain = spec;
  plain["time_limit_s"] = Json::array({5});
  const std::vector<std::pair<std::string, std::string>> bad = {
      {path + " --reference " + dir.write("cut.jsonl", without_one),
       "--reference: " + dir.file("cut.jsonl") +
           ": lacks 1 of the 4 runs of the reference ORLA* "
           "(the first: " +
           first_reference + ")"},
      {path + " --reference " + dir.file("one.jsonl"),
       "--reference: " + dir.file("one.jsonl") +
           ": is a log of another sweep (header.spec differs)"},
      {path + " --size one --reference " + all, "(header.spec differs)"},
      {path + " --reference " + dir.file("absent.jsonl"),
       "--reference: " + dir.file("absent.jsonl")},
      {path + " --reference " + dir.write("timeless.jsonl", timeless),
       "--reference: " + dir.file("timeless.jsonl") +
           ": time_limit_s.relative_to: no run of the reference in mobile/n=005/D=0.2"},
      {writeSpec(dir, "plain.json", plain) + " --reference " + all,
       "--reference: the spec has no relative time limits"},
  };
  for (const auto& [args, message] : bad) {
    for (const std::string shard : {"", " --shard 2/2", " --check"}) {
      const std::string out = dir.file("bad.jsonl");
      const CliResult r =
          runCli("bench " + args + shard + (shard == " --check" ? "" : " -o " + out));
      EXPECT_EQ(r.exit_code, 2) << args << shard;
      EXPECT_NE(r.err.find(message), std::string::npos) << args << shard << ": " << r.err;
      EXPECT_FALSE(std::filesystem::exists(out)) << args << shard;
    }
  }
}

// Every experiment spec at its smoke size: runs in seconds, and every plan passes the validator.
TEST(BenchSmoke, EverySpecInScenesExperimentsRunsAtItsSmokeSize) {
  ScratchDir dir;
  std::size_t specs = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(REARRANGE_SCENES) + "/experiments")) {
    if (e.path().extension() != ".json") continue;
    ++specs;
    const std::string log = dir.file(e.path().stem().string() + ".jsonl");
    const CliResult r = runCli("bench " + e.path().string() + " --size smoke -o " + log);
    EXPECT_EQ(r.exit_code, 0) << e.path() << ": " << r.err;
    const std::vector<Json> rows = rowsOf(log);
    EXPECT_FALSE(rows.empty()) << e.path();
    for (const Json& row : rows) {
      EXPECT_NE(row["status"], "crashed") << row["key"];
      if (row["status"] == "solved") {
        EXPECT_TRUE(row["valid"].get<bool>()) << row["key"] << ": " << row["verdict"];
      }
    }
  }
  EXPECT_GE(specs, 8u);  // at least STRAP paper Figs. 5-8, lattice paper Figs. 6-9
}

}  // namespace
}  // namespace rearrange::testing
