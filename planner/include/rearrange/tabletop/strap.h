#pragma once
// STRAP (Hu et al., ICRA 2025), as its section IV specifies.
//
// State: robot pose + object poses (the robot stands where it placed the last object, so the
// state is the arrangement plus which object moved last). A*: g = MC * m + travel from the
// robot's start through every pick and place; h = MC * l + sum over the l objects not at goal
// of TC(pose, goal), under the instance's robot model (consistent for both, by the triangle
// inequality of the Euclidean and the perimeter metric). Decision policy per object not at its
// goal: to the goal when it is free in the current arrangement, else to each of `buffer_samples`
// uniform samples on the table that is collision-free (n samples as the paper's example,
// profile=paper; buffer_samples_factor k makes it k n; ours, the default profile: at least
// buffer_samples_min = 10, since with n samples at n = 5 the open list empties within
// milliseconds and the plan is 10% dearer on the mobile robot, docs/results.md).
// Redundancy rules: (1) the object moved last is not moved again; (2) an object already in a
// buffer is re-buffered only to samples where it would have collided with the other objects of
// the ancestor state from which it was moved into its current buffer.
// Duplicate states: the same object moved last and every object in the same condition, where
// "at start" and "at goal" are exact (kPoseTolerance) and buffer poses count as equal when they
// fall into the same cell of a grid of side duplicate_tolerance * max(W, H) (default 0.001: one
// unit of the papers' 1000-unit table); states are compared by a 64-bit Zobrist hash of that
// description. A duplicate keeps the lower f; a closed state is not reopened.
// Goal attempting: after every expansion TRLB's local solver (TrlbSolver, a small iteration
// budget) plans from the expanded state to the goal; the path to the state followed by that
// plan (with TRLB's post-processing at the junction) is offered, and every open state with
// f >= the best cost is pruned. A generated state that completes the goal is offered directly.
// Plan refinement (Algorithm 1, strap_refine.h) runs after termination, repeated while the
// cost improves, within refine_time_s past the limit. The open list has a memory budget: beyond
// max_open entries its worst half is dropped (counted as pruned_by_budget).
#include <memory>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/tabletop/geometry.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::tabletop {

struct StrapParams {
  bool goal_attempt = true;                  // TRLB goal attempt after every expansion
  std::int64_t goal_attempt_iterations = 20; // TRLB iterations per goal attempt
  bool goal_attempt_improved = true;         // ours: TrlbOptions{}; false: TrlbOptions::paper()
  bool refine = true;                        // Algorithm 1 after termination
  int buffer_samples = 0;                    // per blocked object and expansion; 0: factor * n
  int buffer_samples_factor = 1;             // with buffer_samples 0: this many samples per object
  int buffer_samples_min = 10;               // ours, with buffer_samples 0: at least this many
  double duplicate_tolerance = 1e-3;         // buffer-pose grid, fraction of max(W, H)
  int refine_samples = 64;                   // candidates per buffer pose in the refinement
  int refine_passes = 10;                    // passes of Algorithm 1 at most
  double refine_time_s = 0.01;               // refinement time allowed past a time limit [s]
  std::size_t max_open = 500000;             // open-list budget (entries)
  std::size_t max_closed = 2000000;          // expanded-state budget; the search ends there
  // For tests: when non-empty, buffer poses are drawn from this finite set (every candidate is
  // tried, in order) instead of uniform samples, so exhaustive search is well defined.
  std::vector<Vec2> candidate_buffers;

  // Buffer samples per blocked object and expansion on an instance of n objects.
  int samplesPerBlockedObject(std::size_t n) const;
};

std::vector<OptionSpec> strapOptionSpecs();
std::unique_ptr<Planner> makeStrapPlanner(const PlannerOptions& options);
std::unique_ptr<Planner> makeStrapPlanner(const StrapParams& params);

}  // namespace rearrange::tabletop
