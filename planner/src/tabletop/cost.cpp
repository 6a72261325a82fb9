#include "rearrange/tabletop/cost.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rearrange/tabletop/stands.h"

namespace rearrange::tabletop {

Vec2 closestBoundaryPoint(const Table& t, const Vec2& p) {
  const double W = t.width, H = t.height;
  const bool inside = p.x() >= 0 && p.x() <= W && p.y() >= 0 && p.y() <= H;
  if (!inside) return Vec2(std::clamp(p.x(), 0.0, W), std::clamp(p.y(), 0.0, H));
  // nearest side; ties resolved in the order bottom, right, top, left
  const double d[4] = {p.y(), W - p.x(), H - p.y(), p.x()};
  int side = 0;
  for (int s = 1; s < 4; ++s)
    if (d[s] < d[side]) side = s;
  switch (side) {
    case 0: return Vec2(p.x(), 0.0);
    case 1: return Vec2(W, p.y());
    case 2: return Vec2(p.x(), H);
    default: return Vec2(0.0, p.y());
  }
}

double perimeterCoordinate(const Table& t, const Vec2& b) {
  const double W = t.width, H = t.height;
  // counter-clockwise from the origin: bottom, right, top, left
  if (b.y() <= 0.0) return b.x();
  if (b.x() >= W) return W + b.y();
  if (b.y() >= H) return W + H + (W - b.x());
  return 2.0 * W + H + (H - b.y());
}

double perimeterDistance(const Table& t, const Vec2& a, const Vec2& b) {
  const double sa = perimeterCoordinate(t, closestBoundaryPoint(t, a));
  const double sb = perimeterCoordinate(t, closestBoundaryPoint(t, b));
  const double d = std::fabs(sa - sb);
  return std::min(d, t.perimeter() - d);
}

PlanCost planCost(const Instance& instance, const std::vector<Action>& actions) {
  const TravelModel tc(instance);
  // a mobile base measures travel between where it stands: a stand the plan gives, otherwise
  // (travel measured from the location's closest boundary point) the location itself
  const bool mobile = instance.robot().type == RobotType::kMobile;
  const auto standFor = [mobile](const Vec2& location, const std::optional<Vec2>& stand) -> const Vec2& {
    return mobile && stand ? *stand : location;
  };
  PlanCost c;
  Vec2 at = instance.robot().start;
  for (const Action& a : actions) {
    const Vec2& pick = standFor(a.pick, a.pick_stand);
    const Vec2& place = standFor(a.place, a.place_stand);
    c.travel += tc(at, pick) + tc(pick, place);
    at = place;
  }
  c.manipulation = instance.manipulationCost() * static_cast<double>(actions.size());
  c.total = c.travel + c.manipulation;
  return c;
}

namespace {

// Least perimeter distance between two sets of boundary arcs (0 when they meet).
double arcSetDistance(const Table& t, const std::vector<BoundaryArc>& a, const std::vector<BoundaryArc>& b) {
  const double P = t.perimeter();
  auto inside = [P](double x, const BoundaryArc& arc) { return std::fmod(x - arc.from + 2 * P, P) <= arc.length; };
  auto circ = [P](double x, double y) {
    const double d = std::fmod(std::fabs(x - y), P);
    return std::min(d, P - d);
  };
  double best = std::numeric_limits<double>::infinity();
  for (const BoundaryArc& u : a)
    for (const BoundaryArc& v : b) {
      if (inside(u.from, v) || inside(v.from, u)) return 0;
      for (double x : {u.from, u.from + u.length})
        for (double y : {v.from, v.from + v.length}) best = std::min(best, circ(x, y));
    }
  return best;
}

}  // namespace

double lowerBound(const Instance& instance, const Arrangement& current) {
  const TravelModel tc(instance);
  // a mobile arm with a reach picks and places from any stand within it: an object's own move
  // costs at least the way between the stands that reach its pose and those that reach its goal
  // (a plain value: GCC 12 takes the optional's payload for uninitialised where it is set)
  const bool with_reach = instance.robot().type == RobotType::kMobile && instance.robot().reach.has_value();
  const double reach = with_reach ? *instance.robot().reach : 0.0;
  double h = 0;
  for (std::size_t i = 0; i < instance.size(); ++i) {
    const Vec2& goal = instance.disk(i).goal;
    if (samePose(current[i], goal)) continue;
    double travel = 0;
    if (with_reach) {
      const double d = arcSetDistance(instance.table(), reachableArcs(instance.table(), current[i], reach),
                                      reachableArcs(instance.table(), goal, reach));
      travel = std::isfinite(d) ? d : 0.0;
    } else {
      travel = tc(current[i], goal);
    }
    h += instance.manipulationCost() + travel;
  }
  return h;
}

double lowerBound(const Instance& instance) { return lowerBound(instance, instance.startArrangement()); }

}  // namespace rearrange::tabletop
