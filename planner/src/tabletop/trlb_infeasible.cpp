// The frozen-group proof of infeasibility (see trlb_infeasible.h).
#include "tabletop/trlb_infeasible.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rearrange::tabletop {
namespace {

struct Circ {
  Vec2 c;
  double r;
};

struct Box {
  double x0, y0, x1, y1;
};

// Where two circles meet; a near-tangency (rounding) counts as one double point.
void circleCircle(const Circ& a, const Circ& b, std::vector<Vec2>& out) {
  const Vec2 d = b.c - a.c;
  const double dist2 = d.squaredNorm();
  if (dist2 == 0) return;  // concentric: no isolated points
  const double dist = std::sqrt(dist2);
  const double along = (a.r * a.r - b.r * b.r + dist2) / (2 * dist);
  double h2 = a.r * a.r - along * along;
  if (h2 < 0) {
    if (h2 < -1e-12 * (a.r + b.r) * (a.r + b.r)) return;
    h2 = 0;
  }
  const double h = std::sqrt(h2);
  const Vec2 base = a.c + d * (along / dist);
  const Vec2 perp(-d.y() / dist, d.x() / dist);
  out.push_back(base + perp * h);
  out.push_back(base - perp * h);
}

// Where a circle meets the line x = v (vertical) or y = v.
void circleLine(const Circ& a, bool vertical, double v, std::vector<Vec2>& out) {
  const double off = v - (vertical ? a.c.x() : a.c.y());
  double h2 = a.r * a.r - off * off;
  if (h2 < 0) {
    if (h2 < -1e-12 * a.r * a.r) return;
    h2 = 0;
  }
  const double h = std::sqrt(h2);
  if (vertical) {
    out.emplace_back(v, a.c.y() + h);
    out.emplace_back(v, a.c.y() - h);
  } else {
    out.emplace_back(a.c.x() + h, v);
    out.emplace_back(a.c.x() - h, v);
  }
}

// Centre positions of a disk of radius r on the table (the validator's tolerance included).
Box onTable(const Table& t, double r) {
  return {r - kContactTolerance, r - kContactTolerance, t.width - r + kContactTolerance,
          t.height - r + kContactTolerance};
}

Box clip(const Box& a, const Box& b) {
  return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
          std::min(a.y1, b.y1)};
}

// A blocker: wherever its centre is in a box, a point closer than r to all four corners
// overlaps it.
struct Lens {
  Vec2 corner[4];
  double r;
  bool covers(const Vec2& p, double margin) const {
    const double reach = r - margin;
    if (reach <= 0) return false;
    for (const Vec2& c : corner)
      if ((p - c).squaredNorm() >= reach * reach) return false;
    return true;
  }
};

}  // namespace

int proveGroupFrozen(const Table& table, const std::vector<double>& radii,
                     const Arrangement& current, const Arrangement& goal,
                     const std::vector<int>& group, double rho, std::size_t& work_budget) {
  if (group.empty() || !(rho > 0)) return -1;
  // the margin: far above rounding (and the error of a near-tangent intersection), far below
  // any gap that matters
  const double eta = 1e-6 * std::max(table.width, table.height);
  const double half = eta / 2;
  if (rho <= 2 * eta) return -1;
  auto box = [&](int j) {
    return Box{current[j].x() - rho, current[j].y() - rho, current[j].x() + rho,
               current[j].y() + rho};
  };
  // some member must leave its box to reach its goal
  int far = -1;
  for (int i : group) {
    const Box b = box(i);
    const double dx = std::max({0.0, b.x0 - goal[i].x(), goal[i].x() - b.x1});
    const double dy = std::max({0.0, b.y0 - goal[i].y(), goal[i].y() - b.y1});
    if (std::hypot(dx, dy) > kPoseTolerance) {
      far = i;
      break;
    }
  }
  if (far < 0) return -1;

  std::vector<Lens> lenses;
  std::vector<Circ> circles;
  std::vector<Vec2> points;
  for (int i : group) {
    // the uncovered set: table positions of i grown by eta, minus the open box shrunk by eta,
    // minus every lens shrunk by eta
    const Box t = onTable(table, radii[i]);
    const Box region{t.x0 - eta, t.y0 - eta, t.x1 + eta, t.y1 + eta};
    const Box b = box(i);
    const Box hole{b.x0 + eta, b.y0 + eta, b.x1 - eta, b.y1 - eta};
    lenses.clear();
    circles.clear();
    for (int j : group) {
      if (j == i) continue;
      const Box y = clip(box(j), onTable(table, radii[j]));
      Lens lens{{Vec2(y.x0, y.y0), Vec2(y.x1, y.y0), Vec2(y.x0, y.y1), Vec2(y.x1, y.y1)},
                radii[i] + radii[j] - kContactTolerance - eta};
      if (lens.r <= 0) continue;
      // a lens lies within r of each corner: skip those that miss the region
      const double nx = std::clamp(lens.corner[0].x(), region.x0, region.x1);
      const double ny = std::clamp(lens.corner[0].y(), region.y0, region.y1);
      if ((Vec2(nx, ny) - lens.corner[0]).norm() >= lens.r) continue;
      lenses.push_back(lens);
      for (const Vec2& c : lens.corner) circles.push_back({c, lens.r});
    }
    auto suspect = [&](const Vec2& p) {
      if (p.x() < region.x0 - half || p.x() > region.x1 + half || p.y() < region.y0 - half ||
          p.y() > region.y1 + half)
        return false;
      if (p.x() > hole.x0 + half && p.x() < hole.x1 - half && p.y() > hole.y0 + half &&
          p.y() < hole.y1 - half)
        return false;
      for (const Lens& l : lenses)
        if (l.covers(p, half)) return false;
      return true;
    };
    // candidates, cheapest first; one uncovered candidate ends the attempt
    const double xs[4] = {region.x0, region.x1, hole.x0, hole.x1};
    const double ys[4] = {region.y0, region.y1, hole.y0, hole.y1};
    auto test = [&](const std::vector<Vec2>& pts) {
      const std::size_t cost = pts.size() * (lenses.size() + 1);
      if (cost > work_budget) {
        work_budget = 0;
        return false;
      }
      work_budget -= cost;
      for (const Vec2& p : pts)
        if (suspect(p)) return false;
      return true;
    };
    points.clear();
    for (double x : xs)
      for (double y : ys) points.emplace_back(x, y);
    for (const Circ& c : circles) {
      points.push_back(c.c + Vec2(c.r, 0));
      points.push_back(c.c - Vec2(c.r, 0));
      points.push_back(c.c + Vec2(0, c.r));
      points.push_back(c.c - Vec2(0, c.r));
    }
    if (!test(points)) return -1;
    points.clear();
    for (const Circ& c : circles) {
      for (double x : xs) circleLine(c, true, x, points);
      for (double y : ys) circleLine(c, false, y, points);
    }
    if (!test(points)) return -1;
    for (std::size_t a = 0; a < circles.size(); ++a) {
      points.clear();
      for (std::size_t c = a + 1; c < circles.size(); ++c) circleCircle(circles[a], circles[c], points);
      if (!test(points)) return -1;
    }
  }
  return far;
}

std::string proveInfeasible(const Instance& instance, const Arrangement& current,
                            const std::vector<std::vector<int>>& components) {
  const std::size_t n = instance.size();
  std::vector<double> radii(n);
  for (std::size_t i = 0; i < n; ++i) radii[i] = instance.radius(i);
  const Arrangement goal = instance.goalArrangement();
  std::vector<std::vector<int>> groups;
  for (const auto& c : components)
    if (c.size() >= 2) groups.push_back(c);
  groups.emplace_back(n);
  std::iota(groups.back().begin(), groups.back().end(), 0);
  std::size_t budget = 2000000;  // point-lens tests in all: a few milliseconds at most
  for (const auto& g : groups) {
    double r = radii[g[0]];
    for (int i : g) r = std::min(r, radii[i]);
    for (double f : {0.5, 0.25, 0.1}) {
      const int object = proveGroupFrozen(instance.table(), radii, current, goal, g, f * r, budget);
      if (object >= 0)
        return "object " + std::to_string(instance.disk(object).id) +
               " can never reach its goal: none of the " + std::to_string(g.size()) +
               " objects it is packed with can move more than " + std::to_string(f * r) +
               " from where it stands";
      if (budget == 0) return {};
    }
  }
  return {};
}

}  // namespace rearrange::tabletop
