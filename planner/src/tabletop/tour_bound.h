#pragma once
// Lower bounds on the robot's travel still to come in ORLA*'s model (every object goes
// start -> goal, or start -> buffer -> goal when an object at its start covers its goal), used by
// the exact ORLA* (allocation=exact) in its heuristic.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/instance.h"

namespace rearrange::tabletop {

// The least total of an assignment of every row to its own column (rows <= columns), by the
// Hungarian method with potentials; cost is rows x columns, row-major.
double leastAssignment(const std::vector<double>& cost, std::size_t rows, std::size_t cols);

// A lower bound on min over b of TC(b, a) + TC(b, c) + TC(b, d) + TC(b, e): stationary, the
// exact least sum (the geometric median of four points is one of them or where two of the
// segments between them cross); mobile, the largest of the three pairings (TC(a, c) + TC(d, e)
// and the two others), which any b exceeds by the triangle inequality.
// The same for three points: stationary, the Fermat point's sum (exact); mobile, the larger of
// half the sum of the three ways between them and the longest one.
double threeLegBound(const TravelModel& tc, const Vec2& a, const Vec2& c, const Vec2& d);
double fourLegBound(const TravelModel& tc, const Vec2& a, const Vec2& c, const Vec2& d,
                    const Vec2& e);

// The least travel over every move order of the model with each buffer's legs shortcut
// (tour_bound.cpp says why it is a lower bound), by dynamic programming over the objects left,
// memoised over one instance. States are (where the robot stands, the objects at their start,
// the objects in a buffer), so instances of up to kMaxObjects objects.
class ShortcutTourBound {
 public:
  static constexpr std::size_t kMaxObjects = 19;
  // where the robot stands: at object k's goal (k), at its start (n + k), at the robot's start
  // (2n), or at a buffer (2n + 1: anywhere)
  ShortcutTourBound(const Instance& instance, const TravelModel& tc);
  std::size_t robotStart() const { return 2 * n_; }
  std::size_t atBuffer() const { return 2 * n_ + 1; }
  // the travel from `robot` of every completion but the carries buffer -> goal of the objects
  // in a buffer now (in `buffered`; the caller counts them), with the objects in `at_start` at
  // their start and the others at their goal (bit k: object k)
  double operator()(std::size_t robot, std::uint32_t at_start, std::uint32_t buffered);
  // the same, with the objects in `started` in a buffer whose legs are shortcut as well: the
  // walk reaches their goal from the place before it
  double afterStarted(std::size_t robot, std::uint32_t at_start, std::uint32_t started,
                      std::uint32_t buffered = 0) {
    return solve(robot, at_start, started, buffered);
  }
  std::size_t states() const { return memo_.size(); }
  // the point of a robot place other than atBuffer()
  Vec2 location(std::size_t at) const;

 private:
  double solve(std::size_t robot, std::uint32_t at_start, std::uint32_t started,
               std::uint32_t buffered);

  const Instance& inst_;
  const TravelModel& tc_;
  std::size_t n_;
  std::vector<std::uint32_t> blockers_;  // k -> the objects whose start covers k's goal
  std::unordered_map<std::uint64_t, double> memo_;
};

}  // namespace rearrange::tabletop
