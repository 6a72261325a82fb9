// ORLA* optimal within its model: the exact buffer allocation against brute force, ORLA*
// against an exhaustive search of the same model, and against every other planner's plans that
// fit the model.
#include <gtest/gtest.h>
#include <cstdio>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/validator.h"
#include "support/tabletop_scenes.h"
#include "tabletop/buffer_allocation.h"
#include "tabletop/tour_bound.h"

namespace rearrange::tabletop {
namespace {

using testing::randomInstance;
using testing::runPlanner;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- the allocation against brute force -----------------------------------------------------

// Candidate buffer centres: a grid over the table's centre rectangle and points on every
// obstacle's rim, where constrained optima lie.
std::vector<Vec2> candidates(const Table& t, const AllocationBuffer& b, int grid, int rim) {
  std::vector<Vec2> out;
  const double r = b.radius;
  for (int i = 0; i <= grid; ++i)
    for (int j = 0; j <= grid; ++j)
      out.emplace_back(r + (t.width - 2 * r) * i / grid, r + (t.height - 2 * r) * j / grid);
  for (const Circle& o : b.obstacles)
    for (int a = 0; a < rim; ++a) {
      const double th = 2 * M_PI * a / rim;
      out.push_back(o.centre + (o.radius + r) * Vec2(std::cos(th), std::sin(th)));
    }
  std::vector<Vec2> free;
  for (const Vec2& p : out)
    if (diskOnTable(t, p, r) && !collidesWithAny(p, r, b.obstacles)) free.push_back(p);
  return free;
}

double bruteForce(const AllocationProblem& p, int grid, int rim) {
  const TravelModel tc(p.robot, p.table);
  const std::size_t m = p.buffers.size();
  std::vector<std::vector<Vec2>> cand(m);
  for (std::size_t k = 0; k < m; ++k) cand[k] = candidates(p.table, p.buffers[k], grid, rim);
  std::vector<Vec2> at(m);
  double best = kInf;
  std::function<void(std::size_t)> rec = [&](std::size_t k) {
    if (k == m) {
      for (const auto& [i, j] : p.disjoint)
        if (disksCollide(at[i], p.buffers[i].radius, at[j], p.buffers[j].radius)) return;
      double c = 0;
      for (std::size_t i = 0; i < m; ++i)
        for (const Vec2& a : p.buffers[i].anchors) c += tc(at[i], a);
      for (const auto& [i, j] : p.links) c += tc(at[i], at[j]);
      best = std::min(best, c);
      return;
    }
    for (const Vec2& q : cand[k]) {
      at[k] = q;
      rec(k + 1);
    }
  };
  rec(0);
  return best;
}

AllocationProblem randomProblem(RobotType robot, int buffers, Rng& rng) {
  AllocationProblem p;
  p.robot = robot;
  for (int k = 0; k < buffers; ++k) {
    AllocationBuffer b;
    b.radius = uniformReal(rng, 0.06, 0.12);
    const int anchors = 1 + static_cast<int>(uniformIndex(rng, 3));
    for (int a = 0; a < anchors; ++a) b.anchors.emplace_back(uniformReal(rng, 0, 1), uniformReal(rng, 0, 1));
    const int obstacles = 1 + static_cast<int>(uniformIndex(rng, 5));
    for (int o = 0; o < obstacles; ++o)
      b.obstacles.push_back({Vec2(uniformReal(rng, 0.1, 0.9), uniformReal(rng, 0.1, 0.9)), uniformReal(rng, 0.06, 0.12)});
    // an obstacle on the anchors' middle, so the unconstrained optimum is covered
    Vec2 mid = Vec2::Zero();
    for (const Vec2& a : b.anchors) mid += a / static_cast<double>(b.anchors.size());
    b.obstacles.push_back({mid, 0.1});
    p.buffers.push_back(b);
  }
  if (buffers == 2) {
    p.links.emplace_back(0, 1);
    p.disjoint.emplace_back(0, 1);
  }
  return p;
}

TEST(BufferAllocation, SingleBufferIsTheOptimumOfAFineSearch) {
  Rng rng(7);
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (int trial = 0; trial < 25; ++trial) {
      const AllocationProblem p = randomProblem(robot, 1, rng);
      AllocationParams params;
      params.gap = 1e-6;
      const AllocationResult r = allocateBuffers(p, params);
      const double brute = bruteForce(p, 200, 2000);
      const std::string what = "trial " + std::to_string(trial) + (robot == RobotType::kMobile ? " mobile" : " stationary");
      if (!std::isfinite(brute)) {
        EXPECT_NE(r.status, AllocationStatus::kOptimal) << what;
        continue;
      }
      ASSERT_EQ(r.status, AllocationStatus::kOptimal) << what;
      ASSERT_EQ(r.poses.size(), 1u);
      // feasible, never worse than the fine search, and certified below it
      EXPECT_TRUE(diskOnTable(p.table, r.poses[0], p.buffers[0].radius)) << what;
      EXPECT_FALSE(collidesWithAny(r.poses[0], p.buffers[0].radius, p.buffers[0].obstacles)) << what;
      EXPECT_LE(r.cost, brute + params.gap) << what;
      EXPECT_LE(r.lower_bound, brute + 1e-12) << what;
      EXPECT_LE(r.lower_bound, r.cost + 1e-12) << what;
      EXPECT_GE(r.lower_bound, r.cost - params.gap - 1e-12) << what;
      // the fine search comes within its resolution of the optimum
      EXPECT_LE(brute - r.cost, 2e-3) << what;
    }
}

TEST(BufferAllocation, CoupledBuffersAreSolvedJointly) {
  Rng rng(11);
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (int trial = 0; trial < 6; ++trial) {
      const AllocationProblem p = randomProblem(robot, 2, rng);
      const AllocationResult r = allocateBuffers(p, AllocationParams{});
      const double brute = bruteForce(p, 30, 120);
      const std::string what = "trial " + std::to_string(trial) + (robot == RobotType::kMobile ? " mobile" : " stationary");
      if (!std::isfinite(brute)) continue;
      ASSERT_TRUE(r.status == AllocationStatus::kOptimal || r.status == AllocationStatus::kFeasible) << what;
      EXPECT_FALSE(disksCollide(r.poses[0], p.buffers[0].radius, r.poses[1], p.buffers[1].radius)) << what;
      // the bound is sound (no candidate beats it) and the result is within its certified gap
      EXPECT_LE(r.lower_bound, brute + 1e-9) << what;
      EXPECT_LE(r.lower_bound, r.cost + 1e-12) << what;
      EXPECT_LE(r.cost, brute + (r.cost - r.lower_bound) + 1e-9) << what;
    }
}

TEST(BufferAllocation, ACoveredTableIsProvenInfeasible) {
  AllocationProblem p;
  AllocationBuffer b;
  b.radius = 0.1;
  b.anchors = {Vec2(0.5, 0.5)};
  for (double x : {0.25, 0.75})
    for (double y : {0.25, 0.75}) b.obstacles.push_back({Vec2(x, y), 0.3});
  p.buffers = {b};
  const AllocationResult r = allocateBuffers(p, AllocationParams{});
  EXPECT_EQ(r.status, AllocationStatus::kInfeasible);
  // two buffers that each fit alone but not together
  AllocationProblem q;
  AllocationBuffer big;
  big.radius = 0.3;
  big.anchors = {Vec2(0.5, 0.5)};
  q.buffers = {big, big, big, big};
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) q.disjoint.emplace_back(i, j);
  q.table.width = 1.1;
  EXPECT_EQ(allocateBuffers(q, AllocationParams{}).status, AllocationStatus::kInfeasible);
}

// ---- ORLA* against an exhaustive search of its model ----------------------------------------

// ORLA*'s model: an object goes to its goal when no object at its start overlaps it, otherwise
// from its start to one buffer, never moves twice in a row, and never leaves its goal. The
// reference enumerates every such move order depth first and allocates each segment's buffers by
// brute force over candidates (a grid and obstacle rims), independently of the allocator.
struct ExhaustiveOrla {
  explicit ExhaustiveOrla(const Instance& i) : inst(i), tc(i) {}
  const Instance& inst;
  TravelModel tc;
  double best = kInf;
  int sequences = 0;

  enum St { kS, kG, kB };
  struct Move {
    int object;
    St from, to;
  };

  // cost of a complete move order, buffers chosen per segment by brute force
  double cost(const std::vector<Move>& moves) {
    double total = inst.manipulationCost() * static_cast<double>(moves.size());
    std::vector<St> st(inst.size(), kS);
    Vec2 robot = inst.robot().start;
    std::size_t a = 0;
    while (a < moves.size()) {
      std::size_t e = a;  // the segment [a, e]
      int open = 0;
      do {
        open += (moves[e].to == kB) - (moves[e].from == kB);
      } while (open > 0 && ++e < moves.size());
      // the buffers of the segment, and their obstacles
      std::vector<std::size_t> into, out_of;
      std::vector<int> buf_of(inst.size(), -1);
      AllocationProblem p;
      p.table = inst.table();
      p.robot = inst.robot().type;
      for (std::size_t m = a; m <= e; ++m)
        if (moves[m].to == kB) {
          buf_of[moves[m].object] = static_cast<int>(p.buffers.size());
          into.push_back(m);
          p.buffers.emplace_back();
        }
      out_of.resize(into.size());
      for (std::size_t m = a; m <= e; ++m)
        if (moves[m].from == kB) out_of[buf_of[moves[m].object]] = m;
      std::vector<St> cur = st;
      for (std::size_t b = 0; b < into.size(); ++b) {
        const int k = moves[into[b]].object;
        AllocationBuffer& ab = p.buffers[b];
        ab.radius = inst.radius(k);
        cur = st;
        for (std::size_t m = a; m < into[b]; ++m) cur[moves[m].object] = moves[m].to;
        for (std::size_t j = 0; j < inst.size(); ++j)
          if (static_cast<int>(j) != k && cur[j] != kB)
            ab.obstacles.push_back({cur[j] == kS ? inst.disk(j).start : inst.disk(j).goal, inst.radius(j)});
        for (std::size_t m = into[b] + 1; m < out_of[b]; ++m)
          if (moves[m].to == kG) ab.obstacles.push_back({inst.disk(moves[m].object).goal, inst.radius(moves[m].object)});
        for (std::size_t c = b + 1; c < into.size(); ++c)
          if (into[c] < out_of[b] && into[b] < out_of[c]) p.disjoint.emplace_back(b, c);
      }
      // waypoints
      std::vector<std::pair<int, Vec2>> wp = {{-1, robot}};
      for (std::size_t m = a; m <= e; ++m) {
        const int k = moves[m].object;
        wp.push_back(moves[m].from == kB ? std::make_pair(buf_of[k], Vec2(Vec2::Zero())) : std::make_pair(-1, inst.disk(k).start));
        wp.push_back(moves[m].to == kB ? std::make_pair(buf_of[k], Vec2(Vec2::Zero())) : std::make_pair(-1, inst.disk(k).goal));
      }
      for (std::size_t w = 1; w < wp.size(); ++w) {
        const auto &u = wp[w - 1], &v = wp[w];
        if (u.first < 0 && v.first < 0) total += tc(u.second, v.second);
        else if (u.first < 0) p.buffers[v.first].anchors.push_back(u.second);
        else if (v.first < 0) p.buffers[u.first].anchors.push_back(v.second);
        else if (u.first != v.first) p.links.emplace_back(u.first, v.first);
      }
      if (!p.buffers.empty()) {
        const double c = p.buffers.size() == 1 ? bruteForce(p, 120, 720) : bruteForce(p, 24, 90);
        if (!std::isfinite(c)) return kInf;
        total += c;
      }
      for (std::size_t m = a; m <= e; ++m) st[moves[m].object] = moves[m].to;
      robot = inst.disk(moves[e].object).goal;
      a = e + 1;
    }
    return total;
  }

  void search(std::vector<St>& st, std::vector<Move>& moves, int last) {
    bool done = true;
    for (St s : st) done = done && s == kG;
    if (done) {
      ++sequences;
      best = std::min(best, cost(moves));
      return;
    }
    for (std::size_t kk = 0; kk < st.size(); ++kk) {
      const int k = static_cast<int>(kk);
      if (st[k] == kG || k == last) continue;
      bool free = true;
      for (std::size_t j = 0; j < st.size(); ++j)
        if (static_cast<int>(j) != k && st[j] == kS &&
            disksCollide(inst.disk(k).goal, inst.radius(k), inst.disk(j).start, inst.radius(j)))
          free = false;
      St to = free ? kG : (st[k] == kS ? kB : kS);
      if (to == kS) continue;
      const St from = st[k];
      st[k] = to;
      moves.push_back({k, from, to});
      search(st, moves, k);
      moves.pop_back();
      st[k] = from;
    }
  }

  double solve() {
    std::vector<St> st(inst.size(), kS);
    for (std::size_t k = 0; k < inst.size(); ++k)
      if (samePose(inst.disk(k).start, inst.disk(k).goal)) st[k] = kG;
    std::vector<Move> moves;
    search(st, moves, -1);
    return best;
  }
};

TEST(OrlaOptimal, AgreesWithExhaustiveSearchOfItsModel) {
  int compared = 0, with_buffers = 0, proved = 0;
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (int n = 3; n <= 4; ++n)
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const Instance inst = randomInstance(n, 0.35, robot, 50 * n + seed);
        ExhaustiveOrla ex(inst);
        const double reference = ex.solve();
        // a budget of expansions, not of time: the result must not depend on the machine's load
        const Plan plan = runPlanner("orla", inst, Termination::iterations(5000000), seed, {"allocation=exact"});
        const std::string what = "n=" + std::to_string(n) + " seed=" + std::to_string(seed) +
                                 (robot == RobotType::kMobile ? " mobile" : " stationary");
        if (!std::isfinite(reference)) {
          EXPECT_NE(plan.status, SolveStatus::kSolved) << what;
          continue;
        }
        ASSERT_EQ(plan.status, SolveStatus::kSolved) << what << ": " << plan.stats.message;
        const ValidationResult v = validatePlan(inst, plan.actions);
        ASSERT_TRUE(v.valid) << what << ": " << v.reason;
        EXPECT_DOUBLE_EQ(v.cost.total, plan.cost.total) << what;
        ASSERT_TRUE(plan.stats.optimal.has_value()) << what;
        if (*plan.stats.optimal) ++proved;
        // optimal: no candidate allocation of any move order is cheaper, and the candidates
        // come within their resolution of it
        // proved optimal within allocation_gap x (W + H) x n, or (two coupled mobile buffers
        // whose proof the node budget cut short) within the gap it certifies
        const double gap = plan.stats.counters.at("optimality_gap");
        if (*plan.stats.optimal) {
          EXPECT_LE(gap, 2e-5 * n) << what;
        }
        EXPECT_LE(gap, 1e-4 * plan.cost.total) << what;
        EXPECT_LE(plan.cost.total, reference + gap + 1e-9) << what;
        EXPECT_LE(plan.stats.counters.at("certified_lower_bound"), reference + 1e-9) << what;
        EXPECT_LE(reference - plan.cost.total, 0.02 * plan.cost.total) << what;
        ++compared;
        if (plan.actions.size() > inst.size()) ++with_buffers;
      }
  EXPECT_GE(compared, 12);
  EXPECT_GE(with_buffers, 4);
  EXPECT_GE(proved, compared - 1);
}

// fourLegBound and threeLegBound: never above the least sum of travel from any point of a fine
// grid to the four (three) points, never below the largest pairing (the largest way), and on
// the stationary robot within the grid's resolution of the grid's least sum (they are the exact
// geometric median's and Fermat point's sums).
TEST(OrlaOptimal, TheFourAndThreeLegBoundsAreTheLeastSumsOfTravelToThePoints) {
  Rng rng(41);
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile}) {
    Table table;
    const TravelModel tc(robot, table);
    for (int trial = 0; trial < 40; ++trial) {
      Vec2 p[4];
      for (Vec2& q : p) q = Vec2(uniformReal(rng, 0, 1), uniformReal(rng, 0, 1));
      double grid = kInf;
      constexpr int kSteps = 100;
      for (int i = 0; i <= kSteps; ++i)
        for (int j = 0; j <= kSteps; ++j) {
          const Vec2 b(static_cast<double>(i) / kSteps, static_cast<double>(j) / kSteps);
          grid = std::min(grid, tc(b, p[0]) + tc(b, p[1]) + tc(b, p[2]) + tc(b, p[3]));
        }
      const double bound = fourLegBound(tc, p[0], p[1], p[2], p[3]);
      const double pairing =
          std::max({tc(p[0], p[1]) + tc(p[2], p[3]), tc(p[0], p[2]) + tc(p[1], p[3]),
                    tc(p[0], p[3]) + tc(p[1], p[2])});
      EXPECT_LE(bound, grid + 1e-12) << trial;
      EXPECT_GE(bound, pairing - 1e-12) << trial;
      if (robot == RobotType::kStationary) {
        EXPECT_GE(bound, grid - 4 * 0.5 * std::sqrt(2.0) / kSteps) << trial;
      }
      // the same for three of the points (threeLegBound)
      double grid3 = kInf;
      for (int i = 0; i <= kSteps; ++i)
        for (int j = 0; j <= kSteps; ++j) {
          const Vec2 b(static_cast<double>(i) / kSteps, static_cast<double>(j) / kSteps);
          grid3 = std::min(grid3, tc(b, p[0]) + tc(b, p[1]) + tc(b, p[2]));
        }
      const double bound3 = threeLegBound(tc, p[0], p[1], p[2]);
      EXPECT_LE(bound3, grid3 + 1e-12) << trial;
      EXPECT_GE(bound3, std::max({tc(p[0], p[1]), tc(p[0], p[2]), tc(p[1], p[2])}) - 1e-12)
          << trial;
      if (robot == RobotType::kStationary) {
        EXPECT_GE(bound3, grid3 - 3 * 0.5 * std::sqrt(2.0) / kSteps) << trial;
      }
    }
  }
}

// The walk bound of the exact ORLA*'s heuristic (tour_bound.h) at the root: MC per object plus
// the least shortcut walk never exceeds the optimum of the model, and equals it when no goal is
// covered by a start (no buffers, so the walk is the plan's travel).
TEST(OrlaOptimal, TheWalkBoundIsBelowTheExhaustiveOptimumAndExactWithoutBuffers) {
  int below = 0, exact = 0;
  double tightness = 1;
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (int n = 3; n <= 4; ++n)
      for (std::uint64_t seed = 1; seed <= 8; ++seed)
        for (double density : {0.02, 0.35}) {
          if (density > 0.1 && seed > 5) continue;
          const Instance inst = randomInstance(n, density, robot, 900 + 50 * n + seed);
          const double reference = ExhaustiveOrla(inst).solve();
          if (!std::isfinite(reference)) continue;
          const TravelModel tc(inst);
          ShortcutTourBound walk(inst, tc);
          std::uint32_t away = 0;
          bool covered = false;
          for (std::size_t k = 0; k < inst.size(); ++k) {
            if (samePose(inst.disk(k).start, inst.disk(k).goal)) continue;
            away |= 1u << k;
          }
          for (std::size_t k = 0; k < inst.size(); ++k)
            for (std::size_t j = 0; j < inst.size(); ++j)
              if (j != k && (away >> k & 1) && (away >> j & 1) &&
                  disksCollide(inst.disk(k).goal, inst.radius(k), inst.disk(j).start,
                               inst.radius(j)))
                covered = true;
          const double bound =
              inst.manipulationCost() * __builtin_popcount(away) + walk(walk.robotStart(), away, 0);
          const std::string what = "n=" + std::to_string(n) + " seed=" + std::to_string(seed) +
                                   " D=" + std::to_string(density) +
                                   (robot == RobotType::kMobile ? " mobile" : " stationary");
          EXPECT_LE(bound, reference + 1e-9) << what;
          ++below;
          if (!covered) {
            EXPECT_NEAR(bound, reference, 1e-9) << what;
            ++exact;
          } else {
            tightness = std::min(tightness, bound / reference);
          }
        }
  EXPECT_GE(below, 40);
  EXPECT_GE(exact, 8);
  EXPECT_LT(below - exact, below);
  std::printf(
      "%d instances, %d without buffers; with buffers the bound is >= %.3f of the optimum\n", below,
      exact, tightness);
}

// A plan fits ORLA*'s model when every object goes start -> goal, or start -> buffer -> goal
// with its goal covered by an object at its start when it left, and never leaves its goal.
bool fitsModel(const Instance& inst, const std::vector<Action>& actions) {
  enum St { kS, kG, kB };
  std::vector<St> st(inst.size(), kS);
  for (std::size_t k = 0; k < inst.size(); ++k)
    if (samePose(inst.disk(k).start, inst.disk(k).goal)) st[k] = kG;
  for (const Action& a : actions) {
    const int k = inst.indexOf(a.object);
    const bool to_goal = samePose(a.place, inst.disk(k).goal);
    if (st[k] == kG) return false;
    if (st[k] == kB && !to_goal) return false;
    if (st[k] == kS && !to_goal) {
      bool blocked = false;
      for (std::size_t j = 0; j < inst.size(); ++j)
        if (static_cast<int>(j) != k && st[j] == kS &&
            disksCollide(inst.disk(k).goal, inst.radius(k), inst.disk(j).start, inst.radius(j)))
          blocked = true;
      if (!blocked) return false;
    }
    st[k] = to_goal ? kG : kB;
  }
  return true;
}

TEST(OrlaOptimal, NoPlanOfAnotherPlannerInTheModelIsCheaper) {
  int instances = 0, fitting = 0;
  for (RobotType robot : {RobotType::kStationary, RobotType::kMobile})
    for (std::uint64_t seed = 1; seed <= 120; ++seed) {
      const int n = 3 + static_cast<int>(seed % 2);
      const Instance inst = randomInstance(n, 0.3, robot, 7000 + seed);
      const Plan orla = runPlanner("orla", inst, Termination::iterations(5000000), seed, {"allocation=exact", "allocation_nodes=20000"});
      if (orla.status != SolveStatus::kSolved || !orla.stats.optimal.value_or(false)) continue;
      ++instances;
      for (const char* name : {"strap", "trlb", "itrlb", "mcts"}) {
        const Plan other = runPlanner(name, inst, Termination::iterations(200), seed);
        if (other.status != SolveStatus::kSolved || !fitsModel(inst, other.actions)) continue;
        ++fitting;
        EXPECT_LE(orla.cost.total, other.cost.total * (1 + 1e-9))
            << name << " seed " << seed << (robot == RobotType::kMobile ? " mobile" : " stationary");
      }
    }
  EXPECT_GE(instances, 200);
  EXPECT_GE(fitting, 400);
  std::printf("%d instances proved optimal, %d plans of other planners in the model\n", instances,
              fitting);
}

}  // namespace
}  // namespace rearrange::tabletop
