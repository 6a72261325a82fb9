#pragma once
// ORLA* (Gao et al., 2023) as the STRAP paper describes it: lazy A* over object arrangements,
// without the robot pose in the state.
//
// Every object is at its start (S), at its goal (G) or in a buffer (B) whose pose is not yet
// decided. Deterministic states (DS) have no object in a buffer; the others are
// non-deterministic (NDS). Policy: an object goes to its goal when no object at its start
// overlaps it, otherwise, when still at its start, to a buffer (any point of the table); objects
// are never re-buffered and never leave their goal. This is the model ORLA* is optimal in.
//
// When a move reaches a DS, the buffers of the segment since the previous DS are allocated
// jointly and exactly (tabletop/buffer_allocation.h: branch and bound to a certified gap of
// `allocation_gap`): each stays on the table clear of everything present while it is occupied,
// at the least travel to and from the locations around it (which may be other buffers). An
// allocation proven infeasible drops the state; one left unresolved by `allocation_nodes` drops
// it with its bound kept in the certificate. g is the allocated cost at a DS and a lower bound
// at an NDS: the certified bound of the last DS plus the segment's travel with every buffer
// eliminated by pairing the legs that meet at it (TC(u, b) + TC(b, v) >= TC(u, v)), counting
// the carry each occupied buffer still owes its goal. h = sum over objects not at goal of
// (MC + TC(pose, goal)), with TC = 0 for an undecided buffer, plus the least assignment of the
// picks still to come to distinct places before them (the robot's place, goals to be filled,
// free buffers). The same pairing bound prunes a DS before its allocation, an allocation stops
// once it cannot beat the best plan (a cutoff), and the sampled search's plan is the first
// incumbent. allocation=sampled (the default) is the earlier stand-in: one buffer at a time by
// sampling, the travel through known waypoints as the NDS bound, no certificate.
// Duplicates: a DS is its statuses and where the robot stands (the goal of the object moved
// last), since its future depends on nothing else, and the cheaper path is kept; an NDS's future
// depends on its segment's unallocated buffers, so NDSs are never merged.
// The result is certified: stats.counters.certified_lower_bound is a bound no plan of the model
// beats, and stats.optimal is true when the search ended with the best plan within
// allocation_gap x n of it.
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
