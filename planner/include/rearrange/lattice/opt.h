#pragma once
// OPT-MBLR: the least-travel plan among all plans with N = N* operations, for any k and any
// lattice shape, by A* over the plans' structure. At N = N* (lattice.md, "Structure") each
// cycle is entered once at one of its cells (the entry), its objects are carried one at a time
// in cycle order, and it is closed back at its entry; the only freedom is the entry, the
// interleaving of the open cycles (at most k objects held) and parking: entering a cycle may
// put down a held object of another open cycle (a deliberate wrong placement), which that
// cycle's closing operation picks back up. A* state: per cycle (unstarted | entry and progress
// | done), which object is parked at each open cycle's entry, and the arm cell.
//
// Pruning: the heuristic is the largest of d(arm, rest) and, for every unfinished cycle, the
// length of its remaining visits in order from the arm and back to rest (for an unstarted cycle
// minimised over its entries); each is consistent, so their maximum is too and the first goal
// popped is optimal. Nodes above an upper bound (a known plan) are not generated. The search
// is exact but exponential: it is for small m (the tests' oracle).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/lattice/planner.h"

namespace rearrange::lattice {

struct OptSearchResult {
  std::vector<Operation> operations;  // the optimum, when found below the upper bound
  double distance = std::numeric_limits<double>::infinity();
  // The search ran to completion: the result (or, when nothing was found, the upper-bound
  // plan) is optimal among plans with N = N*.
  bool complete = false;
  bool out_of_states = false;  // stopped at max_states stored nodes
  std::uint64_t expanded = 0;
  std::uint64_t stored = 0;
};

// Exact search with the instance's k buffers. upper_bound: the distance of a known N* plan
// (infinity: none); plans above it are pruned. Stops (complete = false) when should_stop()
// turns true or more than max_states nodes are stored.
OptSearchResult searchOptimalAtMinOperations(
    const Instance& inst, double upper_bound = std::numeric_limits<double>::infinity(),
    std::size_t max_states = 2000000, const std::function<bool()>& should_stop = {});

// `opt` planner. Options: max_cells (int, 20): larger instances are not searched; max_states
// (int, 2000000). It offers the `dp` plan first (the upper bound, and the answer when the
// search cannot finish), then the optimum. Counter proved_optimal: 1 when the returned plan is
// optimal among N = N* plans, 0 otherwise; expanded, stored.
std::vector<OptionSpec> optOptionSpecs();
std::unique_ptr<Planner> makeOptPlanner(const PlannerOptions& options);

}  // namespace rearrange::lattice
