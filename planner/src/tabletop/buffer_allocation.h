#pragma once
// Exact buffer allocation: where to put the buffers of one segment of a plan (the moves between
// two arrangements with every object at its start or goal) so that the robot's travel is least.
//
// Each buffer is a disk centre b_k in [r_k, W - r_k] x [r_k, H - r_k], clear of the fixed disks
// present while it is occupied, and clear of every other buffer occupied at the same time. The
// travel that depends on the buffers is
//     sum_k sum_{a in anchors_k} TC(b_k, a)  +  sum_{(i, j) in links} TC(b_i, b_j)
// (an anchor is a fixed location visited just before or after the buffer; a link joins a place
// in one buffer and the next pick from another). It is solved by spatial branch and bound over
// one box per buffer, coupled buffers jointly: a box's bound is the least travel from its box
// (stationary: point-to-box distances, and the linearisation of the convex sum of distances;
// mobile: the boundary arcs the box projects onto), boxes covered by one obstacle or by each
// other are infeasible, and the centre of a box, pushed out of the disk it hits, is the
// incumbent's candidate. It ends when the incumbent is within `gap` of the least bound, so the
// reported lower bound certifies the result; an allocation whose every box is proven covered is
// infeasible, and one the node budget cut short says so with its bound.
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "rearrange/common/termination.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/sampling.h"

namespace rearrange::tabletop {

struct AllocationBuffer {
  double radius = 0;
  std::vector<Vec2> anchors;     // each adds TC(b, anchor)
  std::vector<Circle> obstacles;  // fixed disks (centre, radius) present while it is occupied
};

struct AllocationProblem {
  Table table;
  RobotType robot = RobotType::kStationary;
  std::vector<AllocationBuffer> buffers;
  std::vector<std::pair<int, int>> links;     // each adds TC(b_i, b_j)
  std::vector<std::pair<int, int>> disjoint;  // occupied at the same time: must not overlap
  // Optional: an allocation to start from (one pose per buffer); used where feasible.
  std::vector<Vec2> incumbent;
};

struct AllocationParams {
  double gap = 1e-6;                // absolute optimality gap, instance units
  std::size_t max_nodes = 200000;   // boxes per coupled set of buffers
  // No allocation costing this or more is wanted (the caller prunes it): boxes whose bound
  // reaches it are set aside, and when every one is, the result is kAboveCutoff.
  double cutoff = std::numeric_limits<double>::infinity();
  // Polled every few hundred boxes: once it says stop, the search ends as the node budget ends it.
  const Termination* termination = nullptr;
};

enum class AllocationStatus {
  kOptimal,      // cost - lower_bound <= gap
  kFeasible,     // a feasible allocation; the node budget ended the proof (lower_bound holds)
  kInfeasible,   // proven: no allocation exists
  kUnresolved,   // none found and none proven impossible within the budget (lower_bound holds)
  kAboveCutoff,  // proven: every allocation costs at least params.cutoff (lower_bound holds)
};

struct AllocationResult {
  AllocationStatus status = AllocationStatus::kUnresolved;
  std::vector<Vec2> poses;  // one per buffer, when feasible
  double cost = 0;          // the buffers' travel at `poses`
  double lower_bound = 0;   // no allocation has less travel
  std::size_t nodes = 0;    // boxes examined
};

AllocationResult allocateBuffers(const AllocationProblem& problem, const AllocationParams& params);

}  // namespace rearrange::tabletop
