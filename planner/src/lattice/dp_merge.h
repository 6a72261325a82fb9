#pragma once
// TaskSequencesMerge of DP-MBLR (Gao and Yu, Sec. V-A.2): interleave k single-buffer task
// sequences so that the arm travels least. The sequences touch disjoint cells and each holds at
// most one object at a time, so every interleaving is a valid plan for k buffers with the same
// number of operations; only the travel depends on the interleaving.
//
// DP[T, f]: least travel from rest until the first T[j] tasks of every sequence j are done and
// task T[f] of sequence f was the last one (this fixes the arm position). DP[T, f] depends only
// on DP[T - e_f, g], so the merge keeps, for all prod_j (|s_j| + 1) rows T:
//   - the link: which buffer g acted before f, ceil(log2 k) bits per (T, f), packed (a start
//     from rest needs no mark: it is the row T = e_f);
//   - the costs only for a window of the most recent rows: the rows are visited in mixed-radix
//     order with the longest sequence as the slowest digit, so T - e_f lies at most
//     prod_{j != longest} (|s_j| + 1) rows back (the window is the next power of two above).
// For k = 3 that is 0.75 bytes a row where a dense table of costs and links needs 30. At 1D
// m = 1000, three equal sequences of 336 (a random instance has N* = m + H_m - 2 on average)
// need 30 MiB where a dense table needs 1.1 GiB; no instance of 1000 cells needs more than
// 96 MiB (N* <= 3m / 2, three sequences of 500).
// The result is the dense table's, operation for operation (same costs, same tie-breaking:
// the lowest buffer index wins a tie).
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"

namespace rearrange::lattice {

// Rows prod_j (|s_j| + 1) over the non-empty sequences (SIZE_MAX on overflow), and the bytes
// the merge needs: packed links plus the cost window (saturates at SIZE_MAX; 0 for fewer than
// two non-empty sequences).
std::size_t mergeTableRows(const std::vector<std::vector<Operation>>& sequences);
std::size_t mergeTableBytes(const std::vector<std::vector<Operation>>& sequences);

// The cheapest interleaving, from rest back to rest. std::nullopt when the merge would need
// more than memory_budget_bytes (mergeTableBytes) or should_stop() turned true (polled every
// 4096 table rows). Empty sequences are allowed. Time O(rows * k^2).
std::optional<std::vector<Operation>> mergeTaskSequences(
    const Instance& inst, const std::vector<std::vector<Operation>>& sequences,
    std::size_t memory_budget_bytes, const std::function<bool()>& should_stop = {});

}  // namespace rearrange::lattice
