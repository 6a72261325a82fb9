#pragma once
// Monte Carlo tree search, the STRAP paper's MCTS baseline: the robot configuration is part of
// the state (costs are charged from where the robot really is), and the reward follows Huang,
// Zhang and Yu (ICRA 2024).
//
// Actions at a state: for every object k not at its goal (and not the object just moved), move
// k to its goal when nothing overlaps it; otherwise move one of the objects overlapping k's
// goal (chosen at random) to a sampled free pose clear of that goal, or, when no such pose is
// found and k is at its start, k itself to a free pose. Reward of a rollout that ends at depth d
// after travel-plus-manipulation cost g:
//   R = discount^d * (goal_reward * objects_at_goal + [complete] * goal_reward * n - g / L) / (1.4 n)
// with L the longer table side (the papers' 1000 units), so a complete plan is worth 1.4 n
// before its cost, normalised to about 1 for the UCB constant. Rollouts move a random object
// whose goal is free (probability 0.8 when there is one), else clear a random blocked goal;
// they stop at completion or at max_depth = 2n + 2. Every complete rollout is offered as a
// plan (tree path + rollout), so the planner is anytime: the cheapest complete plan so far.
// The tree is bounded by max_nodes; when full, leaves are no longer expanded (counted in stats).
//
// Progressive widening (widening_k > 0, by default k = 1, alpha = 0.5 from the mcts-widening
// sweep; off under profile=paper, whose MCTS samples one pose per object and node): a node
// visited N times may hold widening_k * N^widening_alpha
// children. While it holds fewer, each visit adds one: a further sampled buffer pose for the
// object that one of its expansion's buffer children moves (clear of the same goal), those
// children taken in turn. stats.counters: widened_children (children added so),
// widening_failed (no free pose within buffer_attempts samples), widening_tree_full (max_nodes
// reached), max_buffer_samples (the most buffer poses one node offers one object for clearing
// one goal: 1 without widening).
#include <memory>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::tabletop {

std::vector<OptionSpec> mctsOptionSpecs();
std::unique_ptr<Planner> makeMctsPlanner(const PlannerOptions& options);

}  // namespace rearrange::tabletop
