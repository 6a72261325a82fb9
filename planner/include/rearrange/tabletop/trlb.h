#pragma once
// TRLB (Gao et al., ICRA 2022), the fast feasible tabletop planner, and Iterative TRLB.
//
// One TRLB run grows two search trees of arrangements, one rooted at the start and one at the
// goal. Each iteration picks a random node of one tree and plans toward the other tree's root
// with the local planner: dependency graph, strongly connected components in solving order,
// the running-buffer-minimising primitive plan (trlb_primitive.h), and lazy buffer allocation
// by sampling (trlb_buffers.h). A plan that stops short adds the arrangement it reached as a
// node; the run ends when the trees meet. The plan is the start-tree path followed by the
// reversed goal-tree path, post-processed (TRLB's clean-up, then mergeRepeatedMoves below).
// When an extension first finds nothing new, the run tries to prove that no plan exists
// (trlb_infeasible.h: a group of objects that cannot leave where they stand); with a proof
// it ends `infeasible`, else it goes on until its limit (`timed_out`).
//
// TrlbSolver is the reusable entry point (STRAP's goal attempting calls it after every A*
// expansion): it plans from any arrangement toward the instance's goal within a Termination,
// keeps its scratch memory between calls, and is deterministic given the Rng.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::tabletop {

struct TrlbOptions {
  int buffer_samples = 11;  // fresh samples per buffer and round (TRLB: 11)
  int buffer_rounds = 100;  // retries of the whole buffer set per step (TRLB: 100)
  // A reached arrangement joins a tree only when its stacked centres lie at least this far (L2,
  // as a fraction of the longer table side) from every node of that tree: TRLB's 1 unit of 1000.
  double node_tolerance = 1e-3;
  bool post_process = true;  // drop null moves and merge consecutive moves of one object
  bool merge_repeated = true;  // ours, after post_process: mergeRepeatedMoves below
  // Primitive-plan search states per component and running-buffer limit before the limit is
  // raised (0: exact RBM, exponential on large dense components); dead ends met count too, each
  // time (3000 plans as 2000 did when each dead end was stored once, at 60% of the work).
  std::size_t dfs_states_per_limit = 3000;
  // Further primitive-plan searches at the final limit (more on components of 64 objects and
  // more); the order with the fewest buffered objects is kept (each costs an action).
  int dfs_retries = 8;

  // TRLB as its paper has it: no repeated-move merge, no fewest-buffer retries.
  static TrlbOptions paper();
};

enum class TrlbStatus {
  kSolved,
  kTimedOut,   // the termination condition stopped it first
  kInfeasible  // proven: some object can never reach its goal (see TrlbResult::message)
};
const char* trlbStatusName(TrlbStatus status);

struct TrlbResult {
  TrlbStatus status = TrlbStatus::kTimedOut;
  std::vector<Action> actions;        // object ids; valid from the given arrangement when solved
  PlanCost cost;                      // MC * m + travel from the given robot position
  std::uint64_t iterations = 0;       // local-planner calls (tree extensions) of this run
  std::uint64_t tree_nodes = 0;       // both trees, roots included
  std::uint64_t buffer_failures = 0;  // steps whose buffers could not be sampled
  std::uint64_t dfs_states = 0;       // primitive-plan search states created
  // Work counters, deterministic given the seed (what trlb_bench reports where the machine
  // counts no instructions): disk pairs the dependency graphs tested, children the
  // primitive-plan searches and dives weighed, disk tests of buffer sampling.
  std::uint64_t pair_tests = 0;
  std::uint64_t search_children = 0;
  std::uint64_t buffer_tests = 0;
  int running_buffer = 0;             // largest running buffer a primitive plan needed
  std::string message;                // why infeasible
};

class TrlbSolver {
 public:
  // The instance must outlive the solver.
  explicit TrlbSolver(const Instance& instance, TrlbOptions options = {});
  ~TrlbSolver();
  TrlbSolver(const TrlbSolver&) = delete;
  TrlbSolver& operator=(const TrlbSolver&) = delete;

  // One TRLB run from `current` (object index -> centre, a valid arrangement) to the goal,
  // the robot starting at `robot` (end effector or base, as the instance's robot type says).
  // Stops when budget.shouldStop(iterations_before + its own iterations) holds, checked inside
  // the search and sampling loops too. `out` is overwritten; its memory is reused.
  TrlbStatus solve(const Arrangement& current, const Vec2& robot, const Termination& budget,
                   Rng& rng, TrlbResult& out, std::uint64_t iterations_before = 0);
  // From the instance's start arrangement and robot start.
  TrlbStatus solve(const Termination& budget, Rng& rng, TrlbResult& out,
                   std::uint64_t iterations_before = 0);

  const Instance& instance() const;
  const TrlbOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// TRLB's post-processing, in place: drop moves whose pick and place coincide (samePose) and
// merge consecutive moves of the same object, repeatedly. Keeps every valid plan valid.
void postProcessActions(std::vector<Action>& actions);

// Beyond TRLB: two moves of one object with other moves in between become one, where that
// stays valid (the object waits at its first pick until the second move, or goes to its final
// place at once) and the plan's cost does not rise; repeated until nothing changes. `actions`
// must be valid from `start` with the robot at `robot`. True when anything changed. Each pass
// may cost O(m^2 + m n); `stop` (time and stop flag) is polled per candidate pair, and what is
// merged by then stays merged (every step keeps the plan valid).
bool mergeRepeatedMoves(const Instance& instance, const Arrangement& start, const Vec2& robot,
                        std::vector<Action>& actions, const Termination& stop = Termination());

// MC * m + TC(robot, pick_1) + TC(pick_1, place_1) + ... under the instance's robot model.
PlanCost actionsCost(const Instance& instance, const Vec2& robot,
                     const std::vector<Action>& actions);

// Planner factories and their options, for the registry.
std::vector<OptionSpec> trlbOptionSpecs();
std::vector<OptionSpec> iterativeTrlbOptionSpecs();
std::unique_ptr<Planner> makeTrlbPlanner(const PlannerOptions& options);
std::unique_ptr<Planner> makeIterativeTrlbPlanner(const PlannerOptions& options);

}  // namespace rearrange::tabletop
