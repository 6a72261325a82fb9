// What every lattice planner promises about time, checked over each registered planner on the
// largest instances that keep the suite short: 1D lattices of 1000 and 100000 cells and a
// 300 x 300 lattice, with 1 and 3 buffers, and a 1000 x 1000 one. Each run stops within 50 ms of its limit (the
// planner's reported time and the wall time around solve()), ends solved or timed_out, and a
// plan it returns is valid. The lattice equivalent of the tabletop conformance suite's
// HonoursTheTimeLimitWithin50ms (issue #19).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/planner.h"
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
void expectStopInTime(const std::string& name, const Instance& inst, int attempts = 2) {
  // mcts runs until the limit, not its default rollout budget; the others may finish early
  const std::vector<std::string> options =
      name == "mcts" ? std::vector<std::string>{"max_iterations=0"} : std::vector<std::string>{};
  Plan plan;
  double wall = 0;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    auto planner = latticePlanners().create(name, options);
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

class LatticeTimeLimit : public ::testing::TestWithParam<std::string> {};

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

std::vector<std::string> plannerNames() { return latticePlanners().names(); }

INSTANTIATE_TEST_SUITE_P(Registered, LatticeTimeLimit, ::testing::ValuesIn(plannerNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace rearrange::lattice
