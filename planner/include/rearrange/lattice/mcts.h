#pragma once
// MCTS-MBLR (Gao and Yu, Sec. V-C): Monte Carlo tree search for the general cost
// J = c_p * N + c_t * distance with k buffers, so plans may use more than N* operations when
// that shortens travel enough. Tree nodes are states (mcts_state.h), edges pick-n-swaps from the
// reduced action set. Selection by the paper's eq. 3,
//   argmin_a  w(f(s,a)) / n(f(s,a)) - C sqrt(ln n(s) / n(f(s,a))),
// with w the summed plan cost of the rollouts through a node; costs are divided by the best
// plan's cost so that C does not depend on the units (c_p : c_t = 1 : 1 or 1 : 1e5). Expansion
// adds one untried action (chosen with the caller's Rng); the rollout policy takes productive
// actions only (put an object home, or lift one into a free buffer), the cheapest with
// probability rollout_greedy, else a uniform one.
// Two ways to turn the search into a plan:
//   - committed steps (commit_steps, the paper, profile=paper): step_iterations rollouts from
//     the current state, then the child of least mean cost is committed and becomes the root
//     (its subtree kept), until the goal; the plan is the committed sequence, offered at the end,
//     and a run stopped before the goal has none;
//   - one anytime tree (ours, the default): every rollout from the start is a complete plan and
//     each better one is offered, so the trace never increases.
// Deterministic for a seed and an iteration budget.
#include <memory>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/lattice/planner.h"

namespace rearrange::lattice {

// `mcts` planner. Options: max_iterations (int, 3000; 0: until the termination condition, or
// with commit_steps until the plan is complete; profile=paper: 0), exploration (double, 0.5: C
// of eq. 3), max_nodes (int, 200000: past it the tree stops growing and rollouts start at its
// leaves; with commit_steps the tree then starts again at the current state), rollout_greedy
// (double, 0.5), warm_start (bool, true: offer dp's N* plan first, so the search only reports
// plans that beat it; profile=paper: false), commit_steps (bool, false; profile=paper: true),
// step_iterations (int, 100: rollouts per committed decision).
// Counters: nodes, best_rollout_cost, mcts_improvements (anytime tree), committed_steps.
std::vector<OptionSpec> mctsOptionSpecs();
std::unique_ptr<Planner> makeMctsPlanner(const PlannerOptions& options);

}  // namespace rearrange::lattice
