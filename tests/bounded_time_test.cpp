// Bounded time around the planners (issue #19, part 4): the tabletop generator and `lattice
// simulate` stop at their --time-limit with a message naming it, exit 1 and no output file;
// the grid-binned dependency graph that keeps TRLB's extensions linear is the all-pairs one.
// Wall-time bounds on whole processes allow for start-up and reading on a loaded machine; the
// 50 ms promise itself is checked in-process (generator here, planners in the conformance
// suites).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "rearrange/tabletop/dependency_graph.h"
#include "rearrange/tabletop/generator.h"
#include "support/cli_runner.h"

namespace rearrange {
namespace {

constexpr double kTerminationSlack = 0.050;
constexpr double kProcessSlack = 3.0;  // start-up, reading, Bullet's world building

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(BoundedTime, GeneratorStopsWithin50msOfItsTermination) {
  tabletop::GeneratorDef def;
  def.objects = 100000;  // the largest and densest the command accepts: minutes of relaxation
  def.density = 0.6;
  def.termination = Termination::timeLimit(0.2);
  Rng rng(1);
  const auto t0 = std::chrono::steady_clock::now();
  const auto inst = tabletop::generateInstanceWithin(def, rng);
  EXPECT_LE(secondsSince(t0), 0.2 + kTerminationSlack);
  EXPECT_FALSE(inst.has_value());
}

TEST(BoundedTime, GeneratorWithoutALimitStillGenerates) {
  tabletop::GeneratorDef def;
  def.objects = 30;
  def.density = 0.4;
  Rng rng(2);
  const auto inst = tabletop::generateInstanceWithin(def, rng);
  ASSERT_TRUE(inst.has_value());
  EXPECT_EQ(inst->size(), 30u);
}

TEST(BoundedTime, GenerateCommandEndsAtItsTimeLimitWritingNothing) {
  const testing::ScratchDir dir;
  const std::string out = dir.file("inst.json");
  const auto t0 = std::chrono::steady_clock::now();
  const testing::CliResult r =
      testing::runCli("generate --objects 100000 --density 0.6 --time-limit 0.2 -o " + out);
  EXPECT_LE(secondsSince(t0), 0.2 + kProcessSlack);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("time limit of 0.2 s (--time-limit)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(dir.count(), 0u);
}

TEST(BoundedTime, LatticeSimulateEndsAtItsTimeLimitWritingNothing) {
  const testing::ScratchDir dir;
  const std::string inst = dir.file("inst.json"), plan = dir.file("plan.json"), report = dir.file("report.json");
  ASSERT_EQ(testing::runCli("lattice generate --shape 6x6 --buffers 2 --seed 3 -o " + inst).exit_code, 0);
  ASSERT_EQ(testing::runCli("lattice plan " + inst + " --planner sweep -o " + plan).exit_code, 0);
  // about 40 operations: tens of seconds of simulation without the limit
  const auto t0 = std::chrono::steady_clock::now();
  const testing::CliResult r =
      testing::runCli("lattice simulate " + inst + " " + plan + " --time-limit 0.5 -o " + report);
  EXPECT_LE(secondsSince(t0), 0.5 + kProcessSlack);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("time limit of 0.5 s (--time-limit)"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(report));
}

TEST(BoundedTime, TimeLimitsMustBePositive) {
  EXPECT_EQ(testing::runCli("generate --objects 5 --density 0.2 --time-limit 0").exit_code, 2);
  EXPECT_EQ(testing::runCli("lattice simulate a.json b.json --time-limit -1").exit_code, 2);
}

// the grid and the all-pairs test must give the same edges in the same order
TEST(BoundedTime, GridDependencyGraphIsTheAllPairsGraph) {
  for (std::uint64_t seed : {1u, 2u}) {
    tabletop::GeneratorDef def;
    def.objects = 3000;
    def.density = 0.4;
    Rng rng(seed);
    tabletop::InstanceDef idef = tabletop::generateInstance(def, rng).definition();
    // mixed radii (still valid: shrinking creates no overlap)
    for (tabletop::Disk& d : idef.disks) d.radius *= uniformReal(rng, 0.5, 1.0);
    const tabletop::Instance inst = tabletop::Instance::create(idef);
    const tabletop::DependencyGraph g = tabletop::buildDependencyGraph(inst);
    std::size_t edges = 0;
    for (int gi : g.objects) {
      std::vector<int> expected;
      for (int s : g.objects)
        if (s != gi && tabletop::disksCollide(inst.disk(gi).goal, inst.radius(gi), inst.disk(s).start,
                                              inst.radius(s)))
          expected.push_back(s);
      ASSERT_EQ(g.successors[gi], expected) << "object " << gi;
      edges += expected.size();
    }
    EXPECT_GT(edges, 1000u);  // a real test, not an empty graph
  }
}

}  // namespace
}  // namespace rearrange
