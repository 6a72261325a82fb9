// `rearrange bench` under the things that go wrong in a cluster's life (issue 19): two sweeps on
// one log, runs killed from outside, sweeps killed at random moments and resumed, and logs that
// were edited or belong to another sweep. The sweep's rows must end up exactly those of an
// uninterrupted sweep, and every bad log is exit 2 naming the line and the field.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <random>
#include <thread>
#include <nlohmann/json.hpp>

#include "support/cli_process.h"
#include "support/cli_runner.h"

namespace rearrange::testing {
namespace {

using Json = nlohmann::ordered_json;

std::vector<std::string> linesOf(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Rows by key without what measures time or memory; a key seen twice fails the test.
std::map<std::string, Json> untimedRows(const std::string& log) {
  std::map<std::string, Json> out;
  const std::vector<std::string> lines = linesOf(log);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    Json row = Json::parse(lines[i]);
    for (const char* f :
         {"time_to_first_s", "time_to_best_s", "planning_time_s", "trace_s", "peak_rss_mib"})
      row.erase(f);
    EXPECT_TRUE(out.emplace(row["key"].get<std::string>(), row).second) << "twice: " << row["key"];
  }
  return out;
}

// 108 deterministic lattice runs (iteration budgets), about a second in all.
std::string soakSpec(const ScratchDir& dir) {
  return dir.write("spec.json", R"({
    "name": "soak", "family": "lattice", "base_seed": 5,
    "planners": [{"planner": "single"}, {"label": "DP", "planner": "dp"},
                 {"label": "MCTS", "planner": "mcts", "options": {"max_iterations": 40}}],
    "dimensions": [1], "n": [6, 9, 12], "buffers": [2, 3], "costs": [[1, 1]],
    "instances": 6, "time_limit_s": [20], "iterations": 40, "runs": 1})");
}

// Three runs of Iterative TRLB, which plans until its 1 s limit, so a test can catch one in
// flight.
std::string slowSpec(const ScratchDir& dir) {
  return dir.write("slow.json", R"({
    "name": "slow", "family": "tabletop", "base_seed": 5, "planners": [{"planner": "itrlb"}],
    "robots": ["stationary"], "n": [8], "density": [0.2], "instances": 3,
    "time_limit_s": [1], "runs": 1})");
}

void waitUntil(const std::function<bool()>& ready) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!ready() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(ready()) << "gave up waiting";
}

TEST(BenchReliability, ASecondSweepOnTheSameLogIsRefusedAtOnceNamingTheHolder) {
  ScratchDir dir;
  const std::string spec = slowSpec(dir), log = dir.file("log.jsonl");
  CliProcess first({"bench", spec, "-o", log});
  waitUntil([&] { return !first.children().empty(); });
  const CliResult second = runCli("bench " + spec + " -o " + log);
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_NE(second.err.find("is being written by another process (pid " +
                            std::to_string(first.pid()) + ")"),
            std::string::npos)
      << second.err;
  const CliResult done = first.wait();
  EXPECT_EQ(done.exit_code, 0) << done.err;
  EXPECT_EQ(untimedRows(log).size(), 3u);
  EXPECT_EQ(linesOf(log).size(), 4u);
}

TEST(BenchReliability, ARunKilledFromOutsideIsNotLoggedAndResumeRunsItAgain) {
  ScratchDir dir;
  const std::string spec = slowSpec(dir), log = dir.file("log.jsonl");
  CliProcess sweep({"bench", spec, "-o", log});
  waitUntil([&] { return !sweep.children().empty(); });
  ::kill(sweep.children().front(), SIGTERM);
  const CliResult r = sweep.wait();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted (the run got Terminated)"), std::string::npos) << r.err;
  EXPECT_EQ(untimedRows(log).size(), 2u);  // the other two ran on
  const CliResult resumed = runCli("bench " + spec + " -o " + log);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto rows = untimedRows(log);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& [key, row] : rows) EXPECT_EQ(row["status"], "solved") << key;
}

// The acceptance soak: ten kills with SIGKILL, SIGTERM and SIGINT at seeded random moments,
// each followed by a resume (one job or three at a time), then a last resume to the end.
TEST(BenchReliability, SweepKilledAtRandomMomentsThenResumedEqualsAnUninterruptedOne) {
  ScratchDir dir;
  const std::string spec = soakSpec(dir), whole = dir.file("whole.jsonl"), log = dir.file("log.jsonl");
  const CliResult ref = runCli("bench " + spec + " -o " + whole);
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  std::mt19937_64 rng(19);
  const int signals[] = {SIGKILL, SIGTERM, SIGINT};
  for (int i = 0; i < 10; ++i) {
    // every other sweep runs three runs at once (issue 18): its kills leave the same kind of log
    CliProcess sweep({"bench", spec, "-o", log, "--jobs", i % 2 == 0 ? "1" : "3"});
    std::this_thread::sleep_for(std::chrono::microseconds(rng() % 150000));
    sweep.signal(signals[i % 3]);
    const CliResult r = sweep.wait();
    EXPECT_TRUE(r.exit_code == 128 + signals[i % 3] || r.exit_code == 0) << i << ": " << r.err;
  }
  const CliResult last = runCli("bench " + spec + " -o " + log);
  ASSERT_EQ(last.exit_code, 0) << last.err;
  const auto expected = untimedRows(whole), got = untimedRows(log);
  EXPECT_EQ(got.size(), 108u);
  EXPECT_EQ(got, expected);
  EXPECT_EQ(linesOf(log).size(), 109u);  // header + one row per run, nothing twice
}

// -o naming someone's file (one line without a newline, or several lines) never overwrites it;
// a header cut short by a kill is the only partial content a sweep starts over.
TEST(BenchReliability, AFileThatIsNotALogIsNeverOverwritten) {
  ScratchDir dir;
  const std::string spec = soakSpec(dir);
  for (const std::string& content : {std::string(R"({"my": "precious data"})"), std::string("notes\nmore notes\n")}) {
    const std::string file = dir.write("precious.json", content);
    const CliResult r = runCli("bench " + spec + " -o " + file);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(readText(file), content);
  }
  const std::string torn = dir.write("torn.jsonl", R"({"type":"header","form)");
  ASSERT_EQ(runCli("bench " + spec + " -o " + torn).exit_code, 0);
  EXPECT_EQ(linesOf(torn).size(), 109u);
}

class BadLog : public ::testing::Test {
 protected:
  void SetUp() override {
    spec_ = soakSpec(dir_);
    log_ = dir_.file("log.jsonl");
    ASSERT_EQ(runCli("bench " + spec_ + " -o " + log_).exit_code, 0);
    lines_ = linesOf(log_);
  }
  // Writes the log with row line `line` (1-based, header is line 1) changed by `edit`.
  std::string edited(const std::string& name, std::size_t line,
                     const std::function<void(Json&)>& edit) const {
    std::string text;
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      if (i + 1 == line) {
        Json j = Json::parse(lines_[i]);
        edit(j);
        text += j.dump() + "\n";
      } else {
        text += lines_[i] + "\n";
      }
    }
    return dir_.write(name, text);
  }
  std::string appended(const std::string& name, const Json& row) const {
    std::string text;
    for (const std::string& l : lines_) text += l + "\n";
    return dir_.write(name, text + row.dump() + "\n");
  }
  void expectBad(const std::string& args, const std::string& fragment) const {
    const CliResult r = runCli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }

  ScratchDir dir_;
  std::string spec_, log_;
  std::vector<std::string> lines_;
};

TEST_F(BadLog, ResumeRejectsARowWhoseKeyIsNotAString) {
  const std::string bad = edited("bad.jsonl", 5, [](Json& j) { j["key"] = 5; });
  expectBad("bench " + spec_ + " -o " + bad, "bad.jsonl:5: key: must be a string, got 5");
}

TEST_F(BadLog, ResumeRejectsAForeignKey) {
  const std::string bad = edited("bad.jsonl", 3, [](Json& j) { j["key"] = "1d/n=0099/elsewhere"; });
  expectBad("bench " + spec_ + " -o " + bad, "bad.jsonl:3: key: is not run 1 of the sweep");
}

TEST_F(BadLog, ResumeRejectsARunLoggedTwice) {
  const std::string bad = appended("bad.jsonl", Json::parse(lines_[4]));
  expectBad("bench " + spec_ + " -o " + bad, "bad.jsonl:110: key: appears twice (also line 5)");
}

TEST_F(BadLog, MergeRejectsANonIntegerIndex) {
  const std::string bad = edited("bad.jsonl", 7, [](Json& j) { j["index"] = "x"; });
  expectBad("bench merge " + bad + " -o " + dir_.file("m.jsonl"),
            "bad.jsonl:7: index: must be a non-negative integer, got \"x\"");
}

TEST_F(BadLog, MergeRejectsAnIndexBeyondTheSweep) {
  Json extra = Json::parse(lines_[1]);
  extra["index"] = 999;
  const std::string bad = appended("bad.jsonl", extra);
  expectBad("bench merge " + bad + " -o " + dir_.file("m.jsonl"),
            "bad.jsonl:110: index: must be below the sweep's 108 runs, got 999");
  EXPECT_FALSE(std::filesystem::exists(dir_.file("m.jsonl")));
}

TEST_F(BadLog, MergeRefusesAnOutputThatIsOneOfItsInputs) {
  const std::string before = readText(log_);
  expectBad("bench merge " + log_ + " -o " + log_, "is also an input");
  EXPECT_EQ(readText(log_), before);
}

TEST_F(BadLog, MergeOfTheWholeLogWritesExactlyItsRuns) {
  const CliResult r = runCli("bench merge " + log_ + " -o " + dir_.file("m.jsonl"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(linesOf(dir_.file("m.jsonl")).size(), 109u);
}

}  // namespace
}  // namespace rearrange::testing
