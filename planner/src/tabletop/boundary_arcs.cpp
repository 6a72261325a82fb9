// The boundary points within reach of a location, as arcs of perimeter coordinates.
#include <algorithm>
#include <cmath>

#include "rearrange/tabletop/stands.h"

namespace rearrange::tabletop {
namespace {

// A side of the table, counter-clockwise: where it starts in perimeter coordinates, its length,
// and for a point p its coordinate along the side and its distance from the side's line.
struct Side {
  double offset;
  double length;
  double along;
  double across;
};

}  // namespace

Vec2 boundaryPoint(const Table& t, double s) {
  const double W = t.width, H = t.height;
  s = std::fmod(s, t.perimeter());
  if (s < 0) s += t.perimeter();
  if (s < W) return Vec2(s, 0.0);
  if (s < W + H) return Vec2(W, s - W);
  if (s < 2 * W + H) return Vec2(W - (s - W - H), H);
  return Vec2(0.0, H - (s - 2 * W - H));
}

std::vector<BoundaryArc> reachableArcs(const Table& t, const Vec2& p, double reach) {
  const double W = t.width, H = t.height, P = t.perimeter();
  const Side sides[4] = {{0, W, p.x(), p.y()},
                         {W, H, p.y(), W - p.x()},
                         {W + H, W, W - p.x(), H - p.y()},
                         {2 * W + H, H, H - p.y(), p.x()}};
  // per side, the chord of the reach circle clipped to the side; consecutive pieces that meet at
  // a corner (the same coordinate, exactly) join into one arc
  std::vector<BoundaryArc> arcs;
  for (const Side& s : sides) {
    const double half_sq = reach * reach - s.across * s.across;
    if (half_sq < 0) continue;
    const double half = std::sqrt(half_sq);
    const double lo = std::max(0.0, s.along - half), hi = std::min(s.length, s.along + half);
    if (lo > hi) continue;
    const double from = s.offset + lo, to = s.offset + hi;
    if (!arcs.empty() && arcs.back().from + arcs.back().length >= from)
      arcs.back().length = to - arcs.back().from;
    else
      arcs.push_back({from, to - from});
  }
  if (arcs.empty()) return arcs;
  // the last arc ends where the first begins: across the origin, one arc (or all the boundary)
  BoundaryArc& last = arcs.back();
  if (arcs.front().from <= 0 && last.from + last.length >= P) {
    if (arcs.size() == 1) return {{0, P}};
    last.length = P - last.from + arcs.front().length;  // it keeps the largest `from`
    arcs.erase(arcs.begin());
  }
  return arcs;
}

}  // namespace rearrange::tabletop
