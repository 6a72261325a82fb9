#pragma once
// Buffer-pose optimisation shared by STRAP and ORLA*.
//
// minimiseBufferPose(): the sampling-based minimiser of  sum_j TC(p, anchor_j)  over poses p of a
// disk that lie on the table clear of a set of obstacles (everything that coexists with the
// object while it sits in the buffer). ORLA* used an optimal solver here; this is the
// documented stand-in: candidates are the incumbent, `samples` points drawn half uniformly on
// the table and half uniformly in a square of side 8r around a random convex combination of the
// anchors, then a compass (pattern) search from the best feasible candidate, step 2r halved down
// to r/64. It never returns a pose worse than a feasible incumbent.
//
// refinePlan(): STRAP's plan refinement (Algorithm 1), repeated while the cost improves. Each
// pass walks the actions; when object k moves again at action i after its to-buffer action t,
// the buffer pose of t is re-chosen to minimise TC(p1,p*) + TC(p*,p3) + TC(p2,p*) + TC(p*,p4)
// (p1 = pick of t, p3 = pick of t+1, p2 = place of i-1, p4 = place of i; only p1 and p4 when
// i = t+1), clear of the arrangement before action t (k excluded) and of every place of the
// actions t+1..i-1. Unlike the paper's pseudocode, the constraint is rebuilt from the plan as
// already modified in this pass (its history H would go stale once an earlier buffer moved),
// and k's own to-buffer place is not an obstacle for k.
#include <optional>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"
#include "rearrange/tabletop/sampling.h"

namespace rearrange::tabletop {

struct BufferSearchParams {
  int samples = 64;  // random candidates per buffer pose
};

// Feasible pose minimising sum_j tc(p, anchors[j]), or nothing when no candidate is feasible.
std::optional<Vec2> minimiseBufferPose(const Table& table, const TravelModel& tc, double r,
                                       const std::vector<Circle>& obstacles,
                                       const std::vector<Vec2>& anchors,
                                       const std::optional<Vec2>& incumbent,
                                       const BufferSearchParams& params, Rng& rng);

struct RefineParams {
  BufferSearchParams buffer;
  int max_passes = 10;  // passes of Algorithm 1 while the cost improves
};

struct RefineStats {
  int passes = 0;
  int moved_buffers = 0;  // buffer poses changed, over all passes
};

// Refines a valid plan from the instance's start in place; the cost never increases and the
// plan stays valid. Stops between buffers when stop.shouldStopNow() holds.
RefineStats refinePlan(const Instance& instance, std::vector<Action>& actions,
                       const RefineParams& params, Rng& rng, const Termination& stop);

}  // namespace rearrange::tabletop
