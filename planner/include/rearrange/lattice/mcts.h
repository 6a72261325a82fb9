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
// probability rollout_greedy, else a uniform one. Every rollout is a complete plan; each better
// one is offered, so the planner is anytime and its trace never increases. Deterministic for a
// seed and an iteration budget.
#include <memory>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/lattice/planner.h"

namespace rearrange::lattice {

// `mcts` planner. Options: max_iterations (int, 3000; 0: until the termination condition),
// exploration (double, 0.5: C of eq. 3), max_nodes (int, 200000: past it the tree stops
// growing and rollouts start at its leaves), rollout_greedy (double, 0.5), warm_start (bool,
// true: offer dp's N* plan first, so the search only reports plans that beat it).
// Counters: nodes, mcts_improvements, best_rollout_cost.
std::vector<OptionSpec> mctsOptionSpecs();
std::unique_ptr<Planner> makeMctsPlanner(const PlannerOptions& options);

}  // namespace rearrange::lattice
