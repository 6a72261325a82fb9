// Lattice formats, cost, validator and structure (issue 2 foundation, issue 7 structure).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "rearrange/common/input_error.h"
#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/structure.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::lattice {
namespace {

Instance make(int rows, int cols, std::vector<int> start, int k = 1, double cp = 1, double ct = 1) {
  InstanceDef d;
  d.rows = rows;
  d.cols = cols;
  d.buffers = k;
  d.pick_swap_cost = cp;
  d.travel_cost = ct;
  d.goal.resize(start.size());
  std::iota(d.goal.begin(), d.goal.end(), 1);
  d.start = std::move(start);
  return Instance::create(std::move(d));
}

Instance line(std::vector<int> start, int k = 1) {
  const int m = static_cast<int>(start.size());
  return make(1, m, std::move(start), k);
}

Json fig3Json() {
  return Json::parse(R"({"type": "lattice", "shape": [1, 8], "buffers": 2, "pick_swap_cost": 1.0,
    "travel_cost": 1.0, "start": [2, 3, 1, 5, 7, 8, 4, 6], "goal": [1, 2, 3, 4, 5, 6, 7, 8]})");
}

// The hand-written two-buffer plan of scenes/lattice/fig3-1x8.plan.json (distance 14).
std::vector<Operation> fig3TwoBufferPlan() {
  return {{1, 2, 0}, {2, 3, 2}, {3, 1, 3}, {4, 5, 1}, {5, 7, 5}, {6, 8, 0},
          {7, 4, 7}, {8, 6, 8}, {6, 0, 6}, {4, 1, 4}, {1, 0, 1}};
}

// Runs f, expecting an InputError whose message contains `needle`.
template <typename F>
void expectInputError(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected one mentioning '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// ---- instance ----

TEST(LatticeInstance, AcceptsTheIssueExample) {
  const Instance inst = instanceFromJson(fig3Json());
  EXPECT_EQ(inst.rows(), 1);
  EXPECT_EQ(inst.cols(), 8);
  EXPECT_EQ(inst.buffers(), 2);
  EXPECT_EQ(inst.startObject(1), 2);
  EXPECT_EQ(inst.target(1), 2);  // object 2 belongs in cell 2
  EXPECT_EQ(inst.goalCell(7), 7);
  EXPECT_TRUE(inst.isOneDimensional());
}

TEST(LatticeInstance, RejectsDuplicateObject) {
  expectInputError([] { line({2, 3, 1, 5, 3, 8, 4, 6}); },
                   "start: not a permutation of 1..8 (object 3 appears twice)");
}

TEST(LatticeInstance, RejectsOutOfRangeObjectAndWrongLength) {
  expectInputError([] { line({2, 3, 1, 9, 7, 8, 4, 6}); }, "start: not a permutation of 1..8 (start[3] is 9)");
  InstanceDef d;
  d.rows = 2;
  d.cols = 2;
  d.start = {1, 2, 3};
  d.goal = {1, 2, 3, 4};
  expectInputError([&] { Instance::create(d); }, "start: must have 4 elements");
  d.start = {1, 2, 3, 4};
  d.goal = {1, 1, 3, 4};
  expectInputError([&] { Instance::create(d); }, "goal: not a permutation of 1..4 (object 1 appears twice)");
}

TEST(LatticeInstance, RejectsBadShapeBuffersAndCosts) {
  InstanceDef d;
  d.start = d.goal = {1};
  d.rows = 0;
  expectInputError([&] { Instance::create(d); }, "shape[0]: must be at least 1");
  d.rows = 100000;
  d.cols = 100000;
  expectInputError([&] { Instance::create(d); }, "shape: at most");
  d.rows = d.cols = 1;
  d.buffers = 0;
  expectInputError([&] { Instance::create(d); }, "buffers: must be at least 1");
  d.buffers = 1;
  d.pick_swap_cost = std::nan("");
  expectInputError([&] { Instance::create(d); }, "pick_swap_cost: must be finite");
  d.pick_swap_cost = 1;
  d.travel_cost = -1;
  expectInputError([&] { Instance::create(d); }, "travel_cost: must be non-negative");
}

// ---- io ----

TEST(LatticeIo, InstanceRoundTripIsExact) {
  const Instance a = instanceFromJson(fig3Json());
  const Json j = instanceToJson(a);
  EXPECT_EQ(j, fig3Json());
  EXPECT_EQ(toText(instanceToJson(instanceFromJson(j))), toText(j));
}

TEST(LatticeIo, MalformedInstancesNameTheField) {
  const auto with = [](const char* key, Json value) {
    Json j = fig3Json();
    j[key] = std::move(value);
    return j;
  };
  const auto bad = [](Json j, const std::string& needle) {
    expectInputError([&] { instanceFromJson(j); }, needle);
  };
  bad(with("start", Json::array({2, 3, 1, 5, 3, 8, 4, 6})), "start: not a permutation of 1..8 (object 3 appears twice)");
  bad(with("buffers", "2"), "buffers: must be an integer");
  bad(with("buffers", 0), "buffers: must be a positive integer");
  bad(with("pick_swap_cost", "1"), "pick_swap_cost: must be a number");
  bad(with("travel_cost", std::numeric_limits<double>::quiet_NaN()), "travel_cost: must be finite");
  bad(with("travel_cost", std::numeric_limits<double>::infinity()), "travel_cost: must be finite");
  bad(with("shape", Json::array({1, 8, 1})), "shape: must have 2 elements");
  bad(with("shape", Json::array({0, 8})), "shape[0]: must be a positive integer");
  bad(with("shape", Json::array({1, 2.5})), "shape[1]: must be an integer");
  bad(with("shape", Json::array({2, 8})), "start: must have 16 elements");
  bad(with("shape", Json::array({100000, 100000})), "shape: at most");
  bad(with("start", Json::array({2, 3, 1, 5, 7, 8, 4, "6"})), "start[7]: must be an integer");
  bad(with("type", "tabletop"), "type: must be \"lattice\"");
  bad(with("colour", "red"), "colour: unknown field");
  Json missing = fig3Json();
  missing.erase("goal");
  bad(missing, "goal: is missing");
  bad(Json::array({1, 2}), "(document): must be an object");
}

TEST(LatticeIo, PlanRoundTripAndNulls) {
  Plan p;
  p.planner = "scripted";
  p.operations = fig3TwoBufferPlan();
  p.cost = PlanCost{11, 14.0, 25.0};
  p.stats.trace.push_back(TracePoint{0.5, 3, 25.0});
  const Json j = planToJson(p);
  EXPECT_TRUE(j["operations"][0]["place"].is_null());
  EXPECT_EQ(j["operations"][1]["place"], 2);
  const Plan q = planFromJson(j);
  EXPECT_EQ(q.operations, p.operations);
  EXPECT_EQ(q.cost.operations, 11);
  EXPECT_EQ(toText(planToJson(q)), toText(j));
  // the issue's own example
  const Plan ex = planFromJson(Json::parse(R"({"type": "lattice-plan", "planner": "dp", "status": "solved",
    "operations": [{"cell": 1, "pick": 2, "place": null}, {"cell": 2, "pick": 3, "place": 2}],
    "cost": {"operations": 11, "distance": 14.0, "total": 25.0}, "stats": {}})"));
  EXPECT_EQ(ex.operations.size(), 2u);
  EXPECT_EQ(ex.operations[0].place, kNoObject);
}

TEST(LatticeIo, MalformedPlansNameTheField) {
  const auto bad = [](const char* text, const std::string& needle) {
    expectInputError([&] { planFromJson(Json::parse(text)); }, needle);
  };
  bad(R"({"type": "lattice-plan"})", "operations: is missing");
  bad(R"({"type": "lattice-plan", "operations": [{"cell": 1, "pick": 2}]})", "operations[0].place: is missing");
  bad(R"({"type": "lattice-plan", "operations": [{"cell": "1", "pick": 2, "place": null}]})",
      "operations[0].cell: must be an integer");
  bad(R"({"type": "lattice-plan", "operations": [{"cell": 0, "pick": 2, "place": null}]})",
      "operations[0].cell: must be a positive integer");
  bad(R"({"type": "lattice-plan", "operations": [{"cell": 1, "pick": -2, "place": null}]})",
      "operations[0].pick: must be a positive integer or null");
  bad(R"({"type": "lattice-plan", "operations": [{"cell": 1, "pick": 2, "place": null, "x": 1}]})",
      "operations[0].x: unknown field");
  Json inf_cost = Json::parse(R"({"type": "lattice-plan", "operations": [], "cost": {"operations": 0, "total": 0}})");
  inf_cost["cost"]["distance"] = std::numeric_limits<double>::infinity();
  expectInputError([&] { planFromJson(inf_cost); }, "cost.distance: must be finite");
  bad(R"({"type": "lattice-plan", "operations": [], "status": "done"})", "status: must be solved");
  bad(R"({"type": "lattice-plan", "operations": [], "stats": {"seeds": 1}})", "stats.seeds: unknown field");
}

// ---- cost ----

TEST(LatticeCost, EuclideanDistancesAndFormula) {
  EXPECT_DOUBLE_EQ(cellDistance(4, 1, 16), std::sqrt(18.0));
  EXPECT_DOUBLE_EQ(cellDistance(4, 2, 7), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(cellDistance(4, 5, 8), 3.0);
  const Instance inst = make(1, 8, {2, 3, 1, 5, 7, 8, 4, 6}, 2, 3.0, 0.5);
  const PlanCost c = planCost(inst, fig3TwoBufferPlan());
  EXPECT_EQ(c.operations, 11);
  EXPECT_DOUBLE_EQ(c.distance, 14.0);
  EXPECT_DOUBLE_EQ(c.total, 3.0 * 11 + 0.5 * 14.0);
  EXPECT_DOUBLE_EQ(planCost(inst, {}).distance, 0.0);
}

// ---- validator: valid plans ----

TEST(LatticeValidator, AcceptsTwoBufferPlanWithFormulaCost) {
  const Instance inst = line({2, 3, 1, 5, 7, 8, 4, 6}, 2);
  const ValidationResult v = validatePlan(inst, fig3TwoBufferPlan());
  ASSERT_TRUE(v.valid) << v.reason;
  EXPECT_EQ(v.cost.operations, 11);
  EXPECT_DOUBLE_EQ(v.cost.distance, 14.0);
  EXPECT_DOUBLE_EQ(v.cost.total, 25.0);
}

TEST(LatticeValidator, AcceptsEmptyPlanOnSortedInstanceAnd2DPlan) {
  EXPECT_TRUE(validatePlan(line({1, 2, 3}), {}).valid);
  // 2 x 2, cycle (1 4): object 4 at cell 1, object 1 at cell 4; diagonal sqrt 2 each way
  const Instance inst = make(2, 2, {4, 2, 3, 1});
  const ValidationResult v = validatePlan(inst, {{1, 4, 0}, {4, 1, 4}, {1, 0, 1}});
  ASSERT_TRUE(v.valid) << v.reason;
  EXPECT_DOUBLE_EQ(v.cost.distance, 2 * std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(v.cost.total, 3 + 2 * std::sqrt(2.0));
}

// ---- validator: one test per violation ----

void expectViolation(const Instance& inst, const std::vector<Operation>& ops, Violation kind, int index) {
  const ValidationResult v = validatePlan(inst, ops);
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.violation, kind) << violationName(v.violation) << ": " << v.reason;
  EXPECT_EQ(v.operation_index, index) << v.reason;
  EXPECT_FALSE(v.reason.empty());
}

TEST(LatticeValidator, InvalidCell) {
  expectViolation(line({2, 1}), {{1, 2, 0}, {3, 1, 2}}, Violation::kInvalidCell, 1);
  expectViolation(line({2, 1}), {{0, 2, 0}}, Violation::kInvalidCell, 0);
}

TEST(LatticeValidator, EmptyOperation) {
  expectViolation(line({2, 1}), {{1, 0, 0}}, Violation::kEmptyOperation, 0);
}

TEST(LatticeValidator, PickOfObjectNotInCell) {
  expectViolation(line({2, 1}), {{1, 1, 0}}, Violation::kPickNotInCell, 0);
  // cell 1 is empty after the first pick
  expectViolation(line({2, 1}, 2), {{1, 2, 0}, {1, 2, 0}}, Violation::kPickNotInCell, 1);
}

TEST(LatticeValidator, PlaceOfObjectNotHeld) {
  expectViolation(line({2, 1}), {{1, 2, 0}, {2, 1, 1}}, Violation::kPlaceNotHeld, 1);
  // the object lifted in the same operation does not count as held
  expectViolation(line({2, 1}), {{1, 2, 2}}, Violation::kPlaceNotHeld, 0);
}

TEST(LatticeValidator, CellStillOccupied) {
  expectViolation(line({2, 1, 3}), {{1, 2, 0}, {3, 0, 2}}, Violation::kCellOccupied, 1);
}

TEST(LatticeValidator, BufferOverflow) {
  expectViolation(line({2, 1}), {{1, 2, 0}, {2, 1, 0}}, Violation::kBufferOverflow, 1);
  // two buffers allow it
  EXPECT_TRUE(validatePlan(line({2, 1}, 2), {{1, 2, 0}, {2, 1, 0}, {2, 0, 2}, {1, 0, 1}}).valid);
}

TEST(LatticeValidator, ObjectsStillHeld) {
  expectViolation(line({2, 1}), {{1, 2, 0}}, Violation::kStillHeld, -1);
}

TEST(LatticeValidator, FinalArrangementWrong) {
  expectViolation(line({2, 1}), {}, Violation::kFinalNotGoal, -1);
  const ValidationResult v = validatePlan(line({2, 1}), {});
  EXPECT_EQ(v.cell, 1);
  EXPECT_EQ(v.object, 2);
}

TEST(LatticeValidator, ReportsTheFirstViolation) {
  const Instance inst = line({2, 3, 1, 5, 7, 8, 4, 6}, 2);
  std::vector<Operation> ops = fig3TwoBufferPlan();
  ops[5] = {6, 7, 0};  // wrong object at cell 6; later ones break too
  expectViolation(inst, ops, Violation::kPickNotInCell, 5);
}

// ---- structure: lattice.md test vectors ----

struct Vector1D {
  std::vector<int> start;
  std::int64_t n_star;
  double d1;
  double sweep;  // -1: not given by the reference
};

const std::vector<Vector1D>& referenceVectors() {
  static const std::vector<Vector1D> v = {
      {{4, 2, 5, 1, 3}, 6, 10, 14},
      {{2, 3, 1, 5, 7, 8, 4, 6}, 11, 16, -1},
      {{3, 9, 4, 1, 7, 6, 2, 5, 8}, 10, 24, 26},
      {{7, 1, 5, 4, 6, 2, 3}, 7, 18, -1},
  };
  return v;
}

TEST(LatticeStructure, ReferenceVectorsNStarAndClosedForm) {
  for (const Vector1D& t : referenceVectors()) {
    const Instance inst = line(t.start);
    EXPECT_EQ(minOperations(inst), t.n_star);
    EXPECT_DOUBLE_EQ(optimalSingleBufferDistance1D(inst), t.d1);
    if (t.sweep >= 0) {
      EXPECT_DOUBLE_EQ(sweepDistance1D(inst), t.sweep);
    }
    // the closed form is reachable, so it is at least every lower bound at N*
    EXPECT_LE(lowerBounds(inst).distance_at_min_operations, t.d1 + 1e-9);
  }
}

TEST(LatticeStructure, Fig3CyclesAndGroups) {
  const Instance inst = line({2, 3, 1, 5, 7, 8, 4, 6});
  const std::vector<Cycle> c = nonTrivialCycles(inst);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].cells, (std::vector<int>{1, 2, 3}));  // (2 3 1)
  EXPECT_EQ(c[1].cells, (std::vector<int>{4, 5, 7}));  // (5 7 4)
  EXPECT_EQ(c[2].cells, (std::vector<int>{6, 8}));     // (8 6)
  const auto g = cycleGroups1D(inst, c);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].min_cell, 1);
  EXPECT_EQ(g[0].max_cell, 3);
  EXPECT_EQ(g[1].min_cell, 4);
  EXPECT_EQ(g[1].max_cell, 8);
  EXPECT_EQ(g[1].cycles, (std::vector<int>{1, 2}));
  EXPECT_EQ(uncoveredLength1D(g), 1);
  EXPECT_DOUBLE_EQ(displacement(inst), 14);
  EXPECT_EQ(fixedPoints(inst), 0);
  // 2 * (8 - 1) and displacement / 2 at k = 2
  const LowerBounds lb = lowerBounds(line({2, 3, 1, 5, 7, 8, 4, 6}, 2));
  EXPECT_DOUBLE_EQ(lb.distance, 14);
  EXPECT_EQ(lb.operations, 11);
  EXPECT_DOUBLE_EQ(lb.cost, 25);
}

TEST(LatticeStructure, UncoveredLengthCountsTheWayFromRest) {
  // cycle (3 4) only: G = 3 - 1 = 2, D*_1 = 2 + 4
  const Instance inst = line({1, 2, 4, 3, 5});
  EXPECT_EQ(minOperations(inst), 3);
  EXPECT_DOUBLE_EQ(optimalSingleBufferDistance1D(inst), 6);
  EXPECT_EQ(fixedPoints(inst), 3);
}

TEST(LatticeStructure, Reference2DVector) {
  const std::vector<int> start = {4, 15, 8, 10, 14, 12, 5, 6, 13, 9, 2, 1, 16, 7, 3, 11};
  const Instance inst = make(4, 4, start);
  EXPECT_EQ(minOperations(inst), 18);
  // k = 1: the displacement bound is 36.369, which `single` reaches
  EXPECT_NEAR(lowerBounds(inst).distance, 36.369, 5e-4);
  // k = 2 reaches 31.311, so the bounds must stay below it
  const LowerBounds lb = lowerBounds(make(4, 4, start, 2));
  EXPECT_LE(lb.distance_at_min_operations, 31.311 + 1e-3);
  EXPECT_NEAR(lb.distance_at_min_operations, 29.897, 5e-4);  // the 13-cycle's tour
  EXPECT_THROW(cycleGroups1D(inst, nonTrivialCycles(inst)), std::invalid_argument);
}

TEST(LatticeStructure, NStarIsMMinusFixedPlusCycles) {
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Instance inst = generateInstance(GeneratorDef{3, 5, 1, 1, 1}, rng);
    const auto c = nonTrivialCycles(inst);
    EXPECT_EQ(minOperations(inst), inst.cells() - fixedPoints(inst) + static_cast<int>(c.size()));
  }
}

// ---- generator ----

TEST(LatticeGenerator, PermutationAndDeterminism) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng a(seed), b(seed);
    const Instance x = generateInstance(GeneratorDef{4, 5, 3, 2.0, 0.5}, a);
    const Instance y = generateInstance(GeneratorDef{4, 5, 3, 2.0, 0.5}, b);
    EXPECT_EQ(toText(instanceToJson(x)), toText(instanceToJson(y)));
    EXPECT_EQ(x.buffers(), 3);
    for (int c = 1; c <= x.cells(); ++c) EXPECT_EQ(x.goalObject(c), c);
  }
  Rng a(1), b(2);
  EXPECT_NE(generateInstance(GeneratorDef{1, 30}, a).start(), generateInstance(GeneratorDef{1, 30}, b).start());
  Rng r(1);
  expectInputError([&] { generateInstance(GeneratorDef{0, 3}, r); }, "shape[0]");
}

}  // namespace
}  // namespace rearrange::lattice
