#pragma once
// Where the mobile base drives: a path around the table at a fixed clearance (the table
// rectangle grown by the clearance, corners rounded to quarter circles), facing the table.
// It stops at the perimeter point closest to each location, as the planner's mobile cost model
// (tabletop/cost.h closestBoundaryPoint) measures travel. World units (metres).
#include <vector>

#include "rearrange/tabletop/geometry.h"

namespace rearrange::sim {

struct BasePose {
  double x = 0, y = 0;
  double yaw = 0;  // [rad] heading of the base x axis; facing the table
};

// Base stop for a location: b = closestBoundaryPoint(table, p), base at b + clearance * outward
// normal of b's side, facing inwards.
BasePose baseStop(const tabletop::Table& table, const tabletop::Vec2& p, double clearance);

// Corners the base turns round on the way from the stop of `from` to the stop of `to` (the
// shorter way round, as basePath): each adds a quarter circle of radius clearance to the path.
int cornersPassed(const tabletop::Table& table, const tabletop::Vec2& from, const tabletop::Vec2& to);

// Poses from the stop of `from` to the stop of `to`, the shorter way round, spaced about
// `spacing` apart (both ends included). Yaw is continuous: it starts at `start_yaw` (the
// current joint value, equal to from's yaw modulo 2 pi) and turns by a quarter at each corner.
std::vector<BasePose> basePath(const tabletop::Table& table, const tabletop::Vec2& from,
                               const tabletop::Vec2& to, double clearance, double spacing,
                               double start_yaw);

}  // namespace rearrange::sim
