#pragma once
// Cost models (STRAP's g): a plan costs MC per action plus robot travel
//   TC(robot.start, pick_1) + TC(pick_1, place_1) + sum_{i>=2} [TC(place_{i-1}, pick_i) + TC(pick_i, place_i)]
// with no return at the end. TC depends on the robot:
//  - stationary: Euclidean distance of the end effector in the table plane;
//  - mobile: the base drives along the table perimeter between the boundary points closest to
//    the two locations (or the stands an action gives, stands.h), the shorter way round.
#include <vector>

#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::tabletop {

// Boundary point closest to p. Inside the table, the nearest side wins; ties go to the side
// met first in the order bottom (y = 0), right (x = W), top (y = H), left (x = 0). Outside, p is
// clamped onto the rectangle.
Vec2 closestBoundaryPoint(const Table& table, const Vec2& p);

// Arc-length coordinate in [0, perimeter) of a boundary point, counter-clockwise from (0, 0).
double perimeterCoordinate(const Table& table, const Vec2& boundary_point);

// Shorter way round between the boundary points closest to a and b.
double perimeterDistance(const Table& table, const Vec2& a, const Vec2& b);

// Travel between two locations under a robot model. Precomputes what it can.
class TravelModel {
 public:
  TravelModel(RobotType type, const Table& table) : type_(type), table_(table) {}
  explicit TravelModel(const Instance& instance)
      : TravelModel(instance.robot().type, instance.table()) {}

  double operator()(const Vec2& a, const Vec2& b) const {
    return type_ == RobotType::kStationary ? (a - b).norm() : perimeterDistance(table_, a, b);
  }
  RobotType type() const { return type_; }

 private:
  RobotType type_;
  Table table_;
};

// Cost of an action sequence from the robot's start; the actions are not checked for validity
// (that is the validator's job). A mobile base's travel runs between the actions' stands where
// they give them (pick_stand, place_stand), else between the locations' closest boundary points.
PlanCost planCost(const Instance& instance, const std::vector<Action>& actions);

// h(start) = MC * l + sum over the l objects not at their goal of TC(start_i, goal_i); with a
// mobile robot's reach, TC is the least way between the stands that reach start_i and goal_i.
double lowerBound(const Instance& instance);
// The same for an intermediate arrangement (object index -> centre).
double lowerBound(const Instance& instance, const Arrangement& current);

}  // namespace rearrange::tabletop
