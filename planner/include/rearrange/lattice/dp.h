#pragma once
// DP-MBLR (Gao and Yu, Algorithm 1 and Sec. V-B): plans with the minimum number of
// pick-n-swaps N* that use k buffers to shorten the arm's travel.
//   1. cycle groups (1D: cycles with overlapping ranges; 2D: one group of all cycles);
//   2. per group, cycles to buffers by the bottleneck assignment ILP (assignment.h), one cycle
//      per buffer when there are no more cycles than buffers; in every group buffer 0 gets the
//      most work;
//   3. per buffer, a single-buffer sequence of its cycles by cycle following (1D: cycle
//      switching, which also switches between its cycle groups at 2 * gap; 2D: arborescence
//      splicing);
//   4. the k sequences merged by the DP over k-tuples (dp_merge.h);
//   5. (ours) entry refinement: each buffer's root cycles re-entered at every cell, one buffer
//      at a time, keeping the best merge, within a deterministic budget of merge-table rows.
// Cycle-group switching happens inside each buffer's sequence (step 3) and the merge
// interleaves the buffers' switches, so the groups are chained without a separate pass.
//
// Memory budget: the merge keeps a ring of cost rows and packed back pointers (dp_merge.h; about
// 32 MB for three buffers at 1D m = 1000). When that for k buffers exceeds memory_budget_bytes, the planner
// falls back to k - 1 buffers (a new assignment and merge), and so on down to one buffer, whose
// plan is the single-buffer cycle-following plan. DpResult says how many buffers were merged.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/common/options.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/lattice/planner.h"

namespace rearrange::lattice {

struct DpOptions {
  int buffers = 0;                                     // 0: the instance's k
  std::size_t memory_budget_bytes = std::size_t{512} << 20;  // merge table limit
  double ilp_time_limit_s = 1.0;                       // per assignment ILP
  std::uint64_t refine_rows = 2000000;                 // entry refinement budget (table rows)
};

struct DpResult {
  std::vector<Operation> operations;  // empty when stopped
  bool stopped = false;               // should_stop() fired before a plan was made
  int buffers_requested = 0;
  int buffers_merged = 0;             // min(requested, cycles) unless memory_fallback
  bool memory_fallback = false;       // the k-buffer table exceeded the budget
  std::size_t table_bytes = 0;        // merge table of the buffers merged
  int groups = 0;
  int cycles = 0;                     // non-trivial cycles of the instance
  bool assignment_optimal = true;     // every group's assignment proved optimal
  double merged_distance = 0;         // of the first merge, before entry refinement
  std::uint64_t refine_rows_used = 0;
};

// Throws std::invalid_argument for buffers < 0.
DpResult planDp(const Instance& inst, const DpOptions& options,
                const std::function<bool()>& should_stop = {});

// The per-buffer single-buffer sequences of steps 1-3 for `buffers` buffers (some may be
// empty). Exposed for tests and the benchmark.
std::vector<std::vector<Operation>> dpBufferSequences(const Instance& inst, int buffers,
                                                      double ilp_time_limit_s,
                                                      bool* assignment_optimal = nullptr,
                                                      const std::function<bool()>& should_stop = {});

// `dp` planner. Options: memory_budget_mb (int, 512), ilp_time_limit (double, s, 1),
// refine_rows (int, 2e6; profile=paper: 0), fallback_plans (bool, true; profile=paper: false).
// With fallback_plans it offers the sweep plan first (so a plan exists when stopped early), then
// the single-buffer plan (dp never does worse than `single`), then the merged plan; without,
// the merged plan only, as the paper. With fallback_plans and a k-buffer merge (k >= 3) of
// more than stepping_stone_rows (int, 5e7) table rows, seconds of work, the (k-1)-buffer plan
// is offered before it (counter stepping_stone_buffers). Counters: buffers_merged, memory_fallback,
// merge_table_bytes, merge_distance, refined_distance, refine_rows_used, single_distance,
// assignment_optimal, groups, cycles.
std::vector<OptionSpec> dpOptionSpecs();
std::unique_ptr<Planner> makeDpPlanner(const PlannerOptions& options);

// The single-buffer cycle-following plan `single` makes (1D optimal D*_1, 2D arborescence);
// empty when stopped midway.
std::vector<Operation> singleBufferPlan(const Instance& inst,
                                        const std::function<bool()>& should_stop = {});

// The `sweep` plan (cycles run from rest in order of their smallest cell): linear time, so the
// planners offer it first and hold a plan early; std::nullopt when stopped midway.
std::optional<std::vector<Operation>> sweepPlan(const Instance& inst,
                                                const std::function<bool()>& should_stop = {});

}  // namespace rearrange::lattice
