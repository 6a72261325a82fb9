#pragma once
// TaskSequencesMerge of DP-MBLR (Gao and Yu, Sec. V-A.2): interleave k single-buffer task
// sequences so that the arm travels least. The sequences touch disjoint cells and each holds at
// most one object at a time, so every interleaving is a valid plan for k buffers with the same
// number of operations; only the travel depends on the interleaving.
//
// DP[T, f]: least travel from rest until the first T[j] tasks of every sequence j are done and
// task T[f] of sequence f was the last one (this fixes the arm position). There are
// R = prod_j (|s_j| + 1) rows T, each with k entries f. The rows are visited in mixed-radix order
// (the longest sequence the most significant digit) and DP[T, .] reads only DP[T - e_f, .],
// at most S = R / (max_j |s_j| + 1) rows back, so only the costs of the last S rows are kept
// (a ring of doubles); every entry keeps its back pointer, the previous task's sequence, in
// ceil_pow2(log2 k) bits (k = 2: 1 bit, 3-4: 2, 5-16: 4). Memory: 8 k W + R k b / 8 bytes
// (W the power of two above S, b those bits), about 1/40 of a full table of a cost and a
// buffer index per entry at k = 3. Same recurrence, same order of the minimum over g (ties
// to the lowest g), so the same costs and the same interleaving as a full table.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"

namespace rearrange::lattice {

// Rows prod_j (|s_j| + 1) over the non-empty sequences (SIZE_MAX on overflow), and the bytes
// the merge needs: cost window and back pointers (SIZE_MAX on overflow; 0 for fewer than two
// non-empty sequences).
std::size_t mergeTableRows(const std::vector<std::vector<Operation>>& sequences);
std::size_t mergeTableBytes(const std::vector<std::vector<Operation>>& sequences);

// The cheapest interleaving, from rest back to rest. std::nullopt when the table would exceed
// memory_budget_bytes or should_stop() turned true (polled every 4096 table rows). Empty
// sequences are allowed. Time O(table entries * k).
std::optional<std::vector<Operation>> mergeTaskSequences(
    const Instance& inst, const std::vector<std::vector<Operation>>& sequences,
    std::size_t memory_budget_bytes, const std::function<bool()>& should_stop = {});

}  // namespace rearrange::lattice
