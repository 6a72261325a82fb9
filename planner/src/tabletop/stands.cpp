// The stand optimiser: for a fixed action sequence, the boundary points the base stands at
// (one per pick and per place, in order: locations x_1 .. x_L) that minimise its travel along
// the perimeter, each within reach of its location.
//
// Why the dynamic programme below is exact. Let F_i be the boundary points within reach of x_i
// (arcs, boundary_arcs.cpp), s_0 the base's start and d the perimeter distance (a metric). Take
// any solution s_1 .. s_L and build another, p_1 .. p_L, as follows: p_i = p_{i-1} when that lies
// in F_i; otherwise walk from p_{i-1} along a shortest way to s_i and stop at the first point of
// F_i met, which is the nearest point of F_i counter-clockwise or clockwise of p_{i-1}: an arc
// end. With Phi_i = d(p_i, s_i), each step keeps
//   cost_p(1..i) + Phi_i <= cost_s(1..i):
// staying, Phi_i <= Phi_{i-1} + d(s_{i-1}, s_i) by the triangle inequality; moving, p_i lies on a
// shortest way from p_{i-1} to s_i, so d(p_{i-1}, p_i) + Phi_i = d(p_{i-1}, s_i), again at most
// Phi_{i-1} + d(s_{i-1}, s_i). Phi_0 = 0 and Phi_L >= 0, so p costs no more than s, whatever s
// was. Hence some optimum is of the form "keep the stand while it reaches, else move to the
// nearest arc end one way or the other", and the programme over exactly these choices (states:
// stand position -> cheapest cost so far) finds it. The same argument from any position q shows
// that the optimal cost-to-go is 1-Lipschitz in q, so a state (q, c) makes (p, c') redundant
// when c + d(q, p) < c': such states are dropped.
#include "rearrange/tabletop/stands.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/cost.h"
#include "tabletop/point_text.h"

namespace rearrange::tabletop {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Added to the reach for the arcs, so that a location at exactly the reach (0.3 from a side, as
// 1 - 0.7 rounds) keeps its stand; the validator allows kPoseTolerance, a thousand times more.
constexpr double kReachSlack = 1e-9;

struct State {
  double s;      // perimeter coordinate of the stand
  double cost;   // cheapest travel from the start to here
  int parent;    // index in the previous layer
};

// Perimeter arithmetic for one table. Positions closer than `eps` count as the same.
struct Perimeter {
  double length;
  double eps;

  // counter-clockwise distance from a to b, in [0, length)
  double ccw(double a, double b) const {
    const double d = b - a;
    return d < 0 ? d + length : d;
  }
  double distance(double a, double b) const {
    const double d = ccw(a, b);
    return std::min(d, length - d);
  }
  bool contains(const BoundaryArc& arc, double s) const {
    return ccw(arc.from, s) <= arc.length + eps || ccw(s, arc.from) <= eps;
  }
  double end(const BoundaryArc& arc) const { return std::fmod(arc.from + arc.length, length); }
};

// The positions the next layer offers from a stand at s: s itself when an arc holds it,
// otherwise the nearest arc end counter-clockwise and the nearest clockwise.
void successors(const Perimeter& per, const std::vector<BoundaryArc>& arcs, double s,
                std::vector<double>& out) {
  out.clear();
  double ccw_best = kInf, cw_best = kInf, ccw_at = 0, cw_at = 0;
  for (const BoundaryArc& arc : arcs) {
    if (per.contains(arc, s)) {
      out.push_back(s);
      return;
    }
    const double to_from = per.ccw(s, arc.from);
    if (to_from < ccw_best) ccw_best = to_from, ccw_at = arc.from;
    const double end = per.end(arc);
    const double to_end = per.ccw(end, s);
    if (to_end < cw_best) cw_best = to_end, cw_at = end;
  }
  out.push_back(ccw_at);
  out.push_back(cw_at);
}

// Sorts a layer by position, keeps the cheapest state at each position and drops the states
// another one makes redundant (cost + distance below theirs), found by two sweeps each way.
void compact(const Perimeter& per, std::vector<State>& layer) {
  std::sort(layer.begin(), layer.end(), [](const State& a, const State& b) {
    return a.s != b.s ? a.s < b.s : a.cost != b.cost ? a.cost < b.cost : a.parent < b.parent;
  });
  std::vector<State> merged;
  for (const State& st : layer)
    if (merged.empty() || st.s - merged.back().s > per.eps) merged.push_back(st);
    else if (st.cost < merged.back().cost) merged.back() = st;
  if (merged.size() > 1 && per.ccw(merged.back().s, merged.front().s) <= per.eps) {
    if (merged.back().cost < merged.front().cost) merged.front() = merged.back();
    merged.pop_back();
  }
  const std::size_t n = merged.size();
  std::vector<double> via_other(n, kInf);
  for (int direction : {+1, -1}) {
    double carry = kInf;
    for (std::size_t k = 1; k < 2 * n; ++k) {
      const std::size_t at = direction > 0 ? k % n : (2 * n - k) % n;
      const std::size_t prev = direction > 0 ? (k - 1) % n : (2 * n - k + 1) % n;
      const double gap = direction > 0 ? per.ccw(merged[prev].s, merged[at].s)
                                       : per.ccw(merged[at].s, merged[prev].s);
      carry = std::min(carry, merged[prev].cost) + gap;
      via_other[at] = std::min(via_other[at], carry);
    }
  }
  const auto cheapest = std::min_element(merged.begin(), merged.end(), [](const State& a, const State& b) {
    return a.cost < b.cost;
  });
  layer.clear();
  for (std::size_t k = 0; k < n; ++k)
    if (!(via_other[k] < merged[k].cost) || merged.begin() + static_cast<long>(k) == cheapest)
      layer.push_back(merged[k]);
}


// The input already satisfies the reach: every stand (given, or the closest boundary point) on
// the boundary and within reach of its location.
bool withinReach(const Instance& instance, const std::vector<Action>& actions) {
  const Table& t = instance.table();
  const double reach = instance.robot().reach.value_or(kInf);
  const auto ok = [&](const Vec2& location, const std::optional<Vec2>& stand) {
    const Vec2 at = stand ? *stand : closestBoundaryPoint(t, location);
    return (closestBoundaryPoint(t, at) - at).norm() <= kPoseTolerance &&
           (location - at).norm() <= reach + kPoseTolerance;
  };
  return std::all_of(actions.begin(), actions.end(), [&](const Action& a) {
    return a.pick.allFinite() && a.place.allFinite() && ok(a.pick, a.pick_stand) &&
           ok(a.place, a.place_stand);
  });
}

}  // namespace

StandsResult optimizeStands(const Instance& instance, const std::vector<Action>& actions) {
  if (instance.robot().type != RobotType::kMobile)
    throw std::invalid_argument("optimizeStands: a stationary robot has no stands");
  const Table& t = instance.table();
  const Perimeter per{t.perimeter(), 1e-12 * t.perimeter()};
  const Vec2 start = closestBoundaryPoint(t, instance.robot().start);
  const double reach = instance.robot().reach.value_or(kInf);
  StandsResult out;

  // layer i: the states after location i (pick of action i/2 for even i, its place for odd i)
  std::vector<std::vector<State>> layers{{State{perimeterCoordinate(t, start), 0.0, -1}}};
  layers.reserve(2 * actions.size() + 1);
  std::vector<double> next;
  for (std::size_t i = 0; i < 2 * actions.size(); ++i) {
    const Action& a = actions[i / 2];
    const bool pick = i % 2 == 0;
    const Vec2& location = pick ? a.pick : a.place;
    const std::string head = "action " + std::to_string(i / 2) + ": " + (pick ? "pick " : "place ");
    out.action_index = static_cast<int>(i / 2);
    if (!location.allFinite()) {
      out.reason = head + "is not finite";
      return out;
    }
    const std::vector<BoundaryArc> arcs =
        std::isinf(reach) ? std::vector<BoundaryArc>{{0, per.length}} : reachableArcs(t, location, reach + kReachSlack);
    if (arcs.empty()) {
      out.reason = head + pointText(location) + " is farther than robot.reach " + numberText(reach) +
                   " from every point of the table's boundary";
      return out;
    }
    std::vector<State> layer;
    const std::vector<State>& prev = layers.back();
    for (std::size_t k = 0; k < prev.size(); ++k) {
      successors(per, arcs, prev[k].s, next);
      for (double s : next)
        layer.push_back({s, prev[k].cost + per.distance(prev[k].s, s), static_cast<int>(k)});
    }
    compact(per, layer);
    layers.push_back(std::move(layer));
  }

  // back from the cheapest final state; a position that is the start's is the start's point
  const std::vector<State>& last = layers.back();
  int k = static_cast<int>(std::min_element(last.begin(), last.end(), [](const State& x, const State& y) {
                             return x.cost < y.cost;
                           }) - last.begin());
  out.actions = actions;
  for (std::size_t i = 2 * actions.size(); i > 0; --i) {
    const State& st = layers[i][static_cast<std::size_t>(k)];
    const Vec2 stand = st.s == layers[0][0].s ? start : boundaryPoint(t, st.s);
    Action& a = out.actions[(i - 1) / 2];
    ((i - 1) % 2 == 0 ? a.pick_stand : a.place_stand) = stand;
    k = st.parent;
  }
  out.feasible = true;
  out.action_index = -1;
  out.cost = planCost(instance, out.actions);
  // never worse than stands that already reach (the programme is exact; this guards rounding)
  if (withinReach(instance, actions)) {
    const PlanCost given = planCost(instance, actions);
    if (given.total <= out.cost.total) {
      out.actions = actions;
      out.cost = given;
    }
  }
  return out;
}

Instance withoutReach(const Instance& instance) {
  InstanceDef def = instance.definition();
  def.robot.reach.reset();
  return Instance::create(std::move(def));
}

Plan withOptimalStands(const Instance& instance, Plan plan) {
  const StandsResult r = optimizeStands(instance, plan.actions);
  if (!r.feasible) throw InputError(r.reason);
  plan.actions = r.actions;
  plan.cost = r.cost;
  plan.stats.lower_bound = lowerBound(instance);
  plan.stats.optimal.reset();
  plan.stats.counters.erase("certified_lower_bound");
  plan.stats.counters.erase("optimality_gap");
  return plan;
}

}  // namespace rearrange::tabletop
