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
#include <memory>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::tabletop {

std::vector<OptionSpec> mctsOptionSpecs();
std::unique_ptr<Planner> makeMctsPlanner(const PlannerOptions& options);

}  // namespace rearrange::tabletop
