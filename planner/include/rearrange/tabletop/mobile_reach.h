#pragma once
// mobile-reach: our own planner for a mobile base whose arm reaches robot.reach from where it
// stands (issue 16), after Hu, Wang and Christensen 2025 ("Mobile Manipulation Planning for
// Tabletop Rearrangement"). It is not that paper's algorithm: profile=paper is the default.
//
// State: the arrangement, the object moved last and the base's standing position (a boundary
// point). From a stand the robot picks and places without moving while the location lies within
// robot.reach of it; otherwise the base drives to the nearest end of a reachable arc of the
// location, counter-clockwise or clockwise (both are children). These candidates suffice: for any
// fixed action sequence some optimum keeps the stand while it reaches and otherwise moves to such
// an arc end (the exactness argument of stands.cpp), so the search loses no plan by them.
// A*: g = MC * m + base travel along the perimeter between stands; h = MC * l + the largest, over
// the l objects not at goal, of the perimeter distance from the stand to the boundary within
// reach of the object's pose and of its goal (the base must go to both: admissible, consistent).
// Decision policy per object not at its goal (STRAP's): to the goal when it is free, else to
// buffer samples, a share of them drawn within reach of the current stand (a buffer the arm
// puts down without the base moving), the rest uniform on the table; STRAP's redundancy rules.
// Duplicates: the same object moved last, every object in the same condition (buffer poses on a
// grid, as STRAP) and the stand in the same grid cell of the perimeter; the lower g wins, and a
// closed state reached again more cheaply is explored again (a new node; re-explorations are
// counted). Goal attempts after every expansion: TRLB's local solver from the state (the robot at
// its stand), then optimizeStands over the whole plan. Plans the search completes get
// optimizeStands too (never worse than the search's stands). Refinement after termination: STRAP's
// Algorithm 1 on the plan's buffers (closest-point model), then optimizeStands, kept when cheaper.
//
// Without robot.reach (the closest-point model: every location needs its own stand) and for the
// stationary robot, mobile-reach runs STRAP itself with the same options, so it is exactly as good
// as STRAP there (plans and stats as STRAP's, the planner name mobile-reach).
#include <memory>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/strap.h"

namespace rearrange::tabletop {

struct MobileReachParams {
  // STRAP's settings, with the same meaning here (strap.h); buffer poses and stands share the
  // duplicate grid. Without robot.reach they are STRAP's parameters as they are.
  StrapParams strap;
  // Of the buffer samples per blocked object, the share drawn within robot.reach of the stand the
  // object is picked from (the rest uniform on the table).
  double reachable_buffer_share = 0.5;
};

std::vector<OptionSpec> mobileReachOptionSpecs();
std::unique_ptr<Planner> makeMobileReachPlanner(const PlannerOptions& options);
std::unique_ptr<Planner> makeMobileReachPlanner(const MobileReachParams& params);

}  // namespace rearrange::tabletop
