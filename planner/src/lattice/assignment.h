#pragma once
// Cycle-to-buffer assignment of DP-MBLR (Gao and Yu, Sec. V-A.1): give each cycle to one buffer
// so that the least-loaded buffer does as much work as possible (the bottleneck multiple subset
// sum problem, B-MSSP). Work of a cycle C is its |C| + 1 pick-n-swaps. Solved as an integer
// program with GLPK; with no more items than bins, one item per bin.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rearrange::lattice {

struct BottleneckAssignment {
  std::vector<int> bin;             // bin of each item, 0..bins-1
  std::vector<std::int64_t> load;   // per bin, non-increasing (bins are relabelled so)
  std::int64_t min_load = 0;
  bool proved_optimal = false;      // GLPK proved it (or no choice existed)
  // "one_per_bin", "greedy_at_bound" (greedy reached the LP bound floor(sum / bins): optimal
  // without a solver call), "ilp", "ilp_time_limit" (best found in the limit), "greedy"
  std::string method;
};

// weights >= 1, bins >= 1. The ILP (x_ib binary, z integer; max z; sum_b x_ib = 1;
// load_b >= load_{b+1} to break symmetry; z <= load_{bins-1}) starts from the greedy
// longest-processing-time assignment as its incumbent and stops after ilp_time_limit_s; when
// GLPK returns nothing better the greedy one is kept. Deterministic under an unreached stop.
// should_stop() ends the branch and bound early (GLPK's callback polls it at every node) with
// the best assignment so far; models of more than kMaxIlpColumns x_ib columns are not handed to
// GLPK at all (its simplex cannot be stopped), the greedy assignment stands.
constexpr std::int64_t kMaxIlpColumns = 50000;
BottleneckAssignment assignBottleneck(const std::vector<std::int64_t>& weights, int bins,
                                      double ilp_time_limit_s = 1.0,
                                      const std::function<bool()>& should_stop = {});

// The greedy longest-processing-time assignment alone (heaviest item to the lightest bin).
BottleneckAssignment assignGreedy(const std::vector<std::int64_t>& weights, int bins);

}  // namespace rearrange::lattice
