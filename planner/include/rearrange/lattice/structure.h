#pragma once
// Permutation structure of a lattice instance (reference: shared/reference/lattice.md):
// cycles, the minimum number of pick-n-swaps N*, lower bounds on distance and cost, and in 1D
// the cycle groups and the single-buffer optimum D*_1 = sum |pi(l) - l| + 2 G.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "rearrange/lattice/instance.h"

namespace rearrange::lattice {

// A cycle of the permutation pi (pi(c) = goal cell of the object starting in c), in cycle
// order: the object in cells[i] belongs in cells[i + 1], the one in cells.back() in cells[0].
// cells[0] is the cycle's smallest cell.
struct Cycle {
  std::vector<int> cells;
  int size() const { return static_cast<int>(cells.size()); }
  int minCell() const { return cells.front(); }
  int maxCell() const;
};

// Non-trivial cycles (length >= 2), sorted by their smallest cell.
std::vector<Cycle> nonTrivialCycles(const Instance& inst);
// The same, polling should_stop() every 65536 cells (a pass over a 1000 x 1000 lattice jumps
// through memory at random and takes a good part of a second); std::nullopt when it fired.
std::optional<std::vector<Cycle>> nonTrivialCycles(const Instance& inst,
                                                   const std::function<bool()>& should_stop);
int fixedPoints(const Instance& inst);

// N* = sum over cycles C with |C| >= 2 of (|C| + 1): the fewest operations of any plan, any k.
std::int64_t minOperations(const std::vector<Cycle>& cycles);
std::int64_t minOperations(const Instance& inst);

// Closed tour length of a cycle in cycle order (sum of its objects' start-goal distances).
double cycleTour(const Instance& inst, const Cycle& cycle);
// Total displacement sum over objects of d(start cell, goal cell).
double displacement(const Instance& inst);

struct LowerBounds {
  std::int64_t operations = 0;      // N*
  // Any plan: the arm visits every misplaced cell (2 * farthest from rest) and moves at most k
  // objects at a time (displacement / k).
  double distance = 0;
  // Plans with N = N*: each cycle is visited in cycle order from one entry cell, so also
  // tour(C) + 2 * (distance from rest to C's nearest cell) for every cycle.
  double distance_at_min_operations = 0;
  // c_p * N* + c_t * distance: below the cost of any plan.
  double cost = 0;
};
LowerBounds lowerBounds(const Instance& inst);

// 1D only (isOneDimensional()): non-trivial cycles whose ranges [min, max] overlap, merged.
struct CycleGroup {
  int min_cell = 0;
  int max_cell = 0;
  std::vector<int> cycles;  // indices into nonTrivialCycles(), ascending by smallest cell
};
std::vector<CycleGroup> cycleGroups1D(const Instance& inst, const std::vector<Cycle>& cycles);

// G = (first group's min - rest) + sum of gaps between consecutive groups (0 when sorted).
std::int64_t uncoveredLength1D(const std::vector<CycleGroup>& groups);
// D*_1 = displacement + 2 G: the single-buffer optimum distance at N = N* in 1D.
double optimalSingleBufferDistance1D(const Instance& inst);
// Cycle following without switching: displacement + 2 (largest cycle minimum - rest).
double sweepDistance1D(const Instance& inst);

// Throws std::invalid_argument when the instance is not one-dimensional.
void requireOneDimensional(const Instance& inst, const char* what);

}  // namespace rearrange::lattice
