#pragma once
// ORLA* (Gao et al., 2023) as the STRAP paper describes it: lazy A* over object arrangements,
// without the robot pose in the state.
//
// Every object is at its start (S), at its goal (G) or in a buffer (B) whose pose is not yet
// decided. Deterministic states (DS) have no object in a buffer; the others are
// non-deterministic (NDS). Policy: an object goes to its goal when no object at a known pose
// (S or G) overlaps it, otherwise, when still at its start, to a buffer; objects are never
// re-buffered and never leave their goal. g is exact at a DS and a lower bound at an NDS (robot
// travel through the known waypoints only, by the triangle inequality). When a move reaches a
// DS, the buffer poses of the segment since the previous DS are fixed by backtracking: each is
// chosen collision-free over the whole interval its object sits there, minimising the to-buffer
// plus from-buffer travel (minimiseBufferPose in strap_refine.h: sampling plus compass search,
// the documented stand-in for ORLA*'s optimal solver; one pass in action order, then one pass
// with every neighbour known). A DS whose buffers cannot be allocated is dropped.
// h = sum over objects not at goal of (MC + TC(pose, goal)), with TC = 0 for an undecided buffer.
// Duplicate states (the same S/G/B status of every object) keep the lower f.
// Option goal_attempt (the STRAP paper's Fig. 8 ablation): at every expanded DS, TRLB's local
// solver plans to the goal; its plan, after the path to the DS, is offered, and the open list
// is pruned against the best cost.
#include <memory>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::tabletop {

std::vector<OptionSpec> orlaOptionSpecs();
std::unique_ptr<Planner> makeOrlaPlanner(const PlannerOptions& options);

}  // namespace rearrange::tabletop
