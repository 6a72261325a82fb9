#include "rearrange/sim/base_path.h"

#include <algorithm>
#include <cmath>

#include "rearrange/tabletop/cost.h"

namespace rearrange::sim {
namespace {

using tabletop::Table;
using tabletop::Vec2;

struct Perimeter {
  double w, h, p;
  double start(int side) const {  // coordinate where side begins (ccw from (0, 0))
    const double s[5] = {0, w, w + h, 2 * w + h, p};
    return s[side];
  }
  int sideOf(double u) const {
    if (u < w) return 0;
    if (u < w + h) return 1;
    if (u < 2 * w + h) return 2;
    return 3;
  }
  Vec2 point(double u) const {
    u = std::fmod(std::fmod(u, p) + p, p);
    if (u <= w) return {u, 0};
    if (u <= w + h) return {w, u - w};
    if (u <= 2 * w + h) return {w - (u - w - h), h};
    return {0, h - (u - 2 * w - h)};
  }
};

Vec2 outward(int side) {
  const Vec2 n[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  return n[side & 3];
}

double inwardYaw(int side) {
  const Vec2 n = -outward(side);
  return std::atan2(n.y(), n.x());
}

// Shortest signed angle from a to b.
double angleDiff(double a, double b) { return std::remainder(b - a, 2 * M_PI); }

// The way from the stop of `from` to the stop of `to`, the shorter way round: its perimeter
// coordinates (end unwrapped), direction and the corners passed, in travel order. A stop exactly
// at a corner belongs to the side that starts there (baseStop), so going forward a corner at the
// end is turned, going backwards a corner at the start is.
struct Way {
  double ua = 0, end = 0;
  bool forward = true;
  std::vector<double> corners;
};

Way way(const Table& table, const Vec2& from, const Vec2& to) {
  const Perimeter per{table.width, table.height, table.perimeter()};
  Way w;
  w.ua = tabletop::perimeterCoordinate(table, tabletop::closestBoundaryPoint(table, from));
  const double ub = tabletop::perimeterCoordinate(table, tabletop::closestBoundaryPoint(table, to));
  double ccw = ub - w.ua;
  if (ccw < 0) ccw += per.p;
  w.forward = ccw <= per.p - ccw;
  w.end = w.ua + (w.forward ? ccw : -(per.p - ccw));  // unwrapped
  for (int m = -1; m <= 1; ++m)
    for (int k = 0; k < 4; ++k) {
      const double c = per.start(k) + m * per.p;
      if (w.forward ? (c > w.ua && c <= w.end) : (c > w.end && c <= w.ua)) w.corners.push_back(c);
    }
  std::sort(w.corners.begin(), w.corners.end());
  if (!w.forward) std::reverse(w.corners.begin(), w.corners.end());
  return w;
}

}  // namespace

int cornersPassed(const Table& table, const Vec2& from, const Vec2& to) {
  return static_cast<int>(way(table, from, to).corners.size());
}

BasePose baseStop(const Table& table, const Vec2& p, double clearance) {
  const Vec2 b = tabletop::closestBoundaryPoint(table, p);
  const Perimeter per{table.width, table.height, table.perimeter()};
  const int side = per.sideOf(tabletop::perimeterCoordinate(table, b));
  const Vec2 c = b + clearance * outward(side);
  return {c.x(), c.y(), inwardYaw(side)};
}

std::vector<BasePose> basePath(const Table& table, const Vec2& from, const Vec2& to, double clearance,
                               double spacing, double start_yaw) {
  const Perimeter per{table.width, table.height, table.perimeter()};
  const Way w = way(table, from, to);
  const double ua = w.ua, end = w.end;
  const bool forward = w.forward;
  const double dir = forward ? 1.0 : -1.0;
  const std::vector<double>& corners = w.corners;

  std::vector<BasePose> out;
  int side = per.sideOf(ua);
  double yaw = start_yaw + angleDiff(start_yaw, inwardYaw(side));
  double v = ua;
  auto push = [&](const Vec2& c, double y) { out.push_back({c.x(), c.y(), y}); };
  push(per.point(v) + clearance * outward(side), yaw);
  auto straight = [&](double target) {
    const double length = std::abs(target - v);
    if (length <= 0) return;
    const int n = std::max(1, static_cast<int>(std::ceil(length / spacing)));
    for (int k = 1; k <= n; ++k) push(per.point(v + (target - v) * k / n) + clearance * outward(side), yaw);
    v = target;
  };
  for (double c : corners) {
    straight(c);
    // quarter circle of radius `clearance` around the corner
    const Vec2 corner = per.point(c);
    const double a0 = std::atan2(outward(side).y(), outward(side).x());
    const double turn = dir * M_PI / 2;
    const int n = std::max(2, static_cast<int>(std::ceil(clearance * M_PI / 2 / spacing)));
    for (int k = 1; k <= n; ++k) {
      const double a = a0 + turn * k / n;
      push(corner + clearance * Vec2(std::cos(a), std::sin(a)), yaw + turn * k / n);
    }
    yaw += turn;
    side = (side + (forward ? 1 : 3)) & 3;
  }
  straight(end);
  return out;
}

}  // namespace rearrange::sim
