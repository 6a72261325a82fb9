// What every lattice planner promises about time, checked over each registered planner on the
// largest instances that keep the suite short: 1D lattices of 1000 and 100000 cells and a
// 300 x 300 lattice, with 1 and 3 buffers, and a 1000 x 1000 one. Each run stops within 50 ms of its limit (the
// planner's reported time and the wall time around solve()), ends solved or timed_out, and a
// plan it returns is valid. The lattice equivalent of the tabletop conformance suite's
// HonoursTheTimeLimitWithin50ms (issue #19). Then, on small seeded instances: valid plans whose
// cost is the validator's, N = N* for the planners that promise it, the same bytes for the same
// seed, and the empty plan for a sorted lattice. Every planner is checked in both profiles
// (profile=default and profile=paper, docs/planners.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::lattice {
namespace {

constexpr double kLimit = 0.2;               // small: 5 planners x 6 instances stay near 6 s
#ifdef REARRANGE_SANITIZE_BUILD
// The promise is for optimised builds; ASan+UBSan make the few uninterruptible stretches (a 1D
// splice tree of 10^5 cells, an offer's cost) several times longer, more so beside other tests:
// here the check is that every planner stops, within 200 ms.
constexpr double kTerminationSlack = 0.200;
#else
constexpr double kTerminationSlack = 0.050;  // the promise: stop within 50 ms of the limit
#endif

struct Shape {
  int rows, cols;
};

// A registered planner in one profile.
struct Variant {
  std::string planner, profile;
};

// The options a variant runs with: its profile, and for mcts in the default profile rollouts
// until the limit rather than its default budget (the paper profile already has no budget).
std::vector<std::string> optionsOf(const Variant& v) {
  std::vector<std::string> options = {"profile=" + v.profile};
  if (v.planner == "mcts" && v.profile == "default") options.push_back("max_iterations=0");
  return options;
}

Instance randomInstance(Shape shape, int buffers, std::uint64_t seed) {
  GeneratorDef def;
  def.rows = shape.rows;
  def.cols = shape.cols;
  def.buffers = buffers;
  Rng rng(seed);
  return generateInstance(def, rng);
}

// The planner's own stop, not instance generation or process start-up; the machine is shared,
// so a run over the slack is repeated (alone each overshoots < 10 ms; a planner that really
// overshoots does so every time).
void expectStopInTime(const Variant& variant, const Instance& inst, int attempts = 2) {
  // mcts runs until the limit, not its default rollout budget; the others may finish early
  const std::vector<std::string> options = optionsOf(variant);
  Plan plan;
  double wall = 0;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    auto planner = latticePlanners().create(variant.planner, options);
    Rng rng(1);
    const auto t0 = std::chrono::steady_clock::now();
    plan = planner->solve(inst, Termination::timeLimit(kLimit), rng);
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall <= kLimit + kTerminationSlack) break;
  }
  EXPECT_LE(plan.stats.planning_time_s, kLimit + kTerminationSlack);
  EXPECT_LE(wall, kLimit + kTerminationSlack);
  ASSERT_TRUE(plan.status == SolveStatus::kSolved || plan.status == SolveStatus::kTimedOut)
      << solveStatusName(plan.status) << ": " << plan.stats.message;
  if (plan.status == SolveStatus::kSolved) {
    const ValidationResult v = validatePlan(inst, plan.operations);
    EXPECT_TRUE(v.valid) << v.reason;
  } else {
    EXPECT_TRUE(plan.operations.empty());
  }
}

class LatticeTimeLimit : public ::testing::TestWithParam<Variant> {};

TEST_P(LatticeTimeLimit, StopsWithin50msOfTheLimitOnLargeLattices) {
  for (const Shape shape : {Shape{1, 1000}, Shape{1, 100000}, Shape{300, 300}})
    for (int buffers : {1, 3}) {
      SCOPED_TRACE(std::to_string(shape.rows) + "x" + std::to_string(shape.cols) +
                   " k=" + std::to_string(buffers));
      expectStopInTime(GetParam(), randomInstance(shape, buffers, 7));
    }
}

// The largest lattice the format accepts, 10^6 cells: every stage of every planner polls the stop
// (cycle walk, splicing, emission); only the re-check of an offered plan runs to its end, about
// 20 ms here. Optimised builds only: under ASan+UBSan that re-check alone takes the slack.
TEST_P(LatticeTimeLimit, StopsWithin50msOfTheLimitAtTheLargestSize) {
#ifdef REARRANGE_SANITIZE_BUILD
  GTEST_SKIP() << "the 50 ms promise is for optimised builds at 10^6 cells";
#endif
  static const Instance largest = randomInstance(Shape{1000, 1000}, 2, 9);
  // its few uninterruptible milliseconds (the offer's cost) triple when the suite runs beside
  // other work on two cores: three tries
  expectStopInTime(GetParam(), largest, 3);
}

class LatticeConformance : public ::testing::TestWithParam<Variant> {
 protected:
  Plan solve(const Instance& inst, std::uint64_t seed) const {
    Rng rng(seed);
    return latticePlanners()
        .create(GetParam().planner, {"profile=" + GetParam().profile})
        ->solve(inst, Termination::timeLimit(10), rng);
  }
};

// 1D lattices of 4-16 cells and 2D ones of 6-20, with 1-3 buffers and both cost ratios of Fig. 9
// (small enough for opt to search them).
std::vector<Instance> smallInstances() {
  std::vector<Instance> out;
  Rng gen(31);
  for (int trial = 0; trial < 24; ++trial) {
    const bool two_d = trial % 2 == 1;
    const int side = 2 + static_cast<int>(uniformIndex(gen, 3));
    const int cells = 4 + static_cast<int>(uniformIndex(gen, 13));
    GeneratorDef def{two_d ? side : 1, two_d ? side + 1 : cells, 1 + trial % 3, 1, trial % 4 < 2 ? 1.0 : 1e5};
    out.push_back(generateInstance(def, gen));
  }
  return out;
}

TEST_P(LatticeConformance, ValidPlansWhoseCostIsTheValidators) {
  for (const Instance& inst : smallInstances()) {
    SCOPED_TRACE(std::to_string(inst.rows()) + "x" + std::to_string(inst.cols()) +
                 " k=" + std::to_string(inst.buffers()));
    const Plan p = solve(inst, 3);
    ASSERT_EQ(p.status, SolveStatus::kSolved) << p.stats.message;
    EXPECT_EQ(p.planner, GetParam().planner);
    EXPECT_EQ(p.stats.profile, GetParam().profile);
    const ValidationResult v = validatePlan(inst, p.operations);
    ASSERT_TRUE(v.valid) << v.reason;
    EXPECT_EQ(p.cost.operations, v.cost.operations);
    EXPECT_DOUBLE_EQ(p.cost.distance, v.cost.distance);
    EXPECT_DOUBLE_EQ(p.cost.total, v.cost.total);
    EXPECT_GE(p.cost.total, p.stats.lower_bound - 1e-6);
    EXPECT_EQ(p.stats.counters.count("rejected_invalid_plans"), 0u);
    // mcts minimises c_p N + c_t D and may spend operations beyond N* on less travel
    if (GetParam().planner != "mcts") {
      EXPECT_EQ(p.cost.operations, minOperations(inst));
    }
    ASSERT_FALSE(p.stats.trace.empty());
    for (std::size_t k = 1; k < p.stats.trace.size(); ++k)
      EXPECT_LT(p.stats.trace[k].cost, p.stats.trace[k - 1].cost);
    EXPECT_DOUBLE_EQ(p.stats.trace.back().cost, p.cost.total);
  }
}

TEST_P(LatticeConformance, SameSeedGivesTheSameBytes) {
  Rng gen(5);
  for (const GeneratorDef& def : {GeneratorDef{1, 16, 2, 1, 1}, GeneratorDef{5, 5, 3, 1, 1e5}}) {
    const Instance inst = generateInstance(def, gen);
    Plan a = solve(inst, 42), b = solve(inst, 42);
    for (Plan* p : {&a, &b}) {
      p->stats.planning_time_s = p->stats.time_to_first_s = p->stats.time_to_best_s = 0;
      for (auto& t : p->stats.trace) t.seconds = 0;
    }
    EXPECT_EQ(toText(planToJson(a)), toText(planToJson(b)));
  }
}

TEST_P(LatticeConformance, ASortedLatticeNeedsNoOperation) {
  InstanceDef d;
  d.rows = 3;
  d.cols = 3;
  d.buffers = 2;
  d.start = d.goal = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  const Instance inst = Instance::create(std::move(d));
  const Plan p = solve(inst, 1);
  EXPECT_EQ(p.status, SolveStatus::kSolved);
  EXPECT_TRUE(p.operations.empty());
  EXPECT_DOUBLE_EQ(p.cost.total, 0);
}

std::vector<Variant> variantsOf(const std::string& profile) {
  std::vector<Variant> out;
  for (const std::string& name : latticePlanners().names()) out.push_back({name, profile});
  return out;
}

std::string variantName(const ::testing::TestParamInfo<Variant>& info) { return info.param.planner; }

INSTANTIATE_TEST_SUITE_P(Registered, LatticeTimeLimit, ::testing::ValuesIn(variantsOf("default")), variantName);
INSTANTIATE_TEST_SUITE_P(PaperProfile, LatticeTimeLimit, ::testing::ValuesIn(variantsOf("paper")), variantName);
INSTANTIATE_TEST_SUITE_P(Registered, LatticeConformance, ::testing::ValuesIn(variantsOf("default")), variantName);
INSTANTIATE_TEST_SUITE_P(PaperProfile, LatticeConformance, ::testing::ValuesIn(variantsOf("paper")), variantName);

TEST(LatticeConformanceList, AnUnknownProfileIsAnInputErrorNamingIt) {
  for (const std::string& name : latticePlanners().names()) {
    try {
      latticePlanners().create(name, {"profile=fast"});
      ADD_FAILURE() << name << " took profile=fast";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--option profile: must be paper or default, got 'fast'"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace rearrange::lattice
