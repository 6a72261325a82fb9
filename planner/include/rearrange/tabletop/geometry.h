#pragma once
// Planar geometry of the tabletop problem: points, disks, the table rectangle, and the two
// predicates every module shares (collision and containment) with one stated tolerance.
#include <cmath>

#include <Eigen/Core>

namespace rearrange::tabletop {

using Vec2 = Eigen::Vector2d;

// Disks may touch: two disks collide only when their centres are closer than r_i + r_j by more
// than kContactTolerance. A centre may lie outside [r, W - r] by at most the same amount.
// Units are the instance's (metres for our scenes), so 1e-9 is a nanometre.
inline constexpr double kContactTolerance = 1e-9;

// Two poses are "the same" (an object is at its pick point, at its goal) within this distance.
inline constexpr double kPoseTolerance = 1e-6;

struct Table {
  double width = 1.0;   // x extent [m]
  double height = 1.0;  // y extent [m]

  double area() const { return width * height; }
  double perimeter() const { return 2.0 * (width + height); }
};

inline bool disksCollide(const Vec2& a, double ra, const Vec2& b, double rb) {
  const double reach = ra + rb - kContactTolerance;
  return (a - b).squaredNorm() < reach * reach;
}

// A disk of radius r centred at p lies fully on the table.
inline bool diskOnTable(const Table& t, const Vec2& p, double r) {
  return p.x() >= r - kContactTolerance && p.x() <= t.width - r + kContactTolerance &&
         p.y() >= r - kContactTolerance && p.y() <= t.height - r + kContactTolerance;
}

inline bool samePose(const Vec2& a, const Vec2& b) { return (a - b).norm() <= kPoseTolerance; }

}  // namespace rearrange::tabletop
