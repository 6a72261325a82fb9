#pragma once
// Single-buffer cycle following with splicing, shared by the `single` and `sweep` planners and
// meant for the per-buffer sequences of later multi-buffer planners.
//
// A splice tree says how the cycles are chained. Each non-trivial cycle is entered at one of its
// cells (its entry); the arm lifts the object there, carries each object to its goal in cycle
// order and ends back at the entry. A root cycle is run from the rest position with empty hands.
// A child cycle is spliced into a carry of its parent (the carry of the object in parent cell
// cells[edge] to cells[edge + 1]): on the way, the arm swaps the carried object into the
// child's entry (a deliberate wrong placement), runs the child, and picks the carried object
// back up when the child returns. Every cycle still costs |C| + 1 operations, so any splice tree
// gives N = N*; only the distance depends on the tree.
#include <functional>
#include <optional>
#include <vector>

#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/lattice/structure.h"

namespace rearrange::lattice {

struct SpliceTree {
  static constexpr int kRoot = -1;
  struct Node {
    int parent = kRoot;  // parent cycle index, or kRoot
    int edge = 0;        // parent carry cells[edge] -> cells[edge + 1] it is spliced into
    int entry = 0;       // index into this cycle's cells where it is entered
  };
  std::vector<Node> nodes;      // one per cycle, same indices as the cycle list
  std::vector<int> root_order;  // root cycles, in the order they are run from rest
};

// Splice cost of cell w into the segment a -> b: d(a, w) + d(w, b) - d(a, b).
double spliceCost(const Instance& inst, int a, int w, int b);

// Emits the operations of the tree. Children on the same carry are visited in order of their
// entry's projection onto the carry direction (exact in 1D). Iterative, so long chains of
// nested cycles cannot overflow the stack. Throws std::invalid_argument for malformed trees.
std::vector<Operation> emitSpliceTree(const Instance& inst, const std::vector<Cycle>& cycles,
                                      const SpliceTree& tree);
// The same, polling should_stop() about once per 2^16 operations: std::nullopt when it turned
// true (a 10^6-cell plan takes tens of milliseconds to emit, longer than a limit's slack).
std::optional<std::vector<Operation>> emitSpliceTree(const Instance& inst, const std::vector<Cycle>& cycles,
                                                     const SpliceTree& tree,
                                                     const std::function<bool()>& should_stop);

// Every cycle a root, entered at its smallest cell, run in order of that cell: the baseline
// cycle sweep (no switching).
SpliceTree sweepTree(const std::vector<Cycle>& cycles);

// 1D optimum (Yu 2021): cycle switching at each cycle's smallest cell, which a carry of an
// earlier cycle of the same group crosses for free; the first cycle of each later group is
// spliced into a carry that touches the previous group's largest cell (cost 2 * gap).
// Distance = D*_1. Requires a one-dimensional instance; O(m log m).
SpliceTree optimalTree1D(const Instance& inst, const std::vector<Cycle>& cycles);

// 2D (any shape): the splice cost of every ordered pair of cycles (cheapest carry of one and
// entry cell of the other), root edges of 2 * (distance from rest to the nearest cell), then a
// minimum spanning arborescence from the root (Chu-Liu/Edmonds) and root cycles run in
// nearest-neighbour order. Computing the splice costs takes O(m^2) distance evaluations. With
// more than kMaxArborescenceCycles cycles (rare: random permutations have about ln m) the
// O(n^2)-memory, O(n^3)-time arborescence is replaced by Prim-style greedy attachment (always
// splice in the cheapest cycle next), which needs O(n) memory. std::nullopt when should_stop()
// turns true midway (polled about once per 2^18 distance evaluations, in every phase).
constexpr int kMaxArborescenceCycles = 600;
std::optional<SpliceTree> arborescenceTree(const Instance& inst, const std::vector<Cycle>& cycles,
                                           const std::function<bool()>& should_stop = {});

// Minimum spanning arborescence (Chu-Liu/Edmonds) of a dense directed graph on n nodes rooted
// at `root`; weight[u][v] is the edge u -> v (infinity: no edge). Returns parent[v] (parent of
// root: -1). Throws std::invalid_argument when some node is unreachable. O(n^3); small n.
// Empty when should_stop() turned true (polled once per contraction level and every 4096 edges).
std::vector<int> minimumArborescence(const std::vector<std::vector<double>>& weight, int root,
                                     const std::function<bool()>& should_stop = {});

}  // namespace rearrange::lattice
