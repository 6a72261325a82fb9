// DP-MBLR: assignment per cycle group, per-buffer cycle following, DP merge (see dp.h).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lattice/assignment.h"
#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/cycle_following.h"
#include "rearrange/lattice/dp.h"
#include "lattice/dp_merge.h"
#include "rearrange/lattice/structure.h"

namespace rearrange::lattice {
namespace {

// One buffer's cycles (sorted by smallest cell, as the cycle list is) and how they are chained:
// 1D cycle switching, 2D arborescence splicing.
struct BufferCycles {
  std::vector<Cycle> cycles;
  SpliceTree tree;
};

// false when stopped
bool chain(const Instance& inst, BufferCycles& b, const std::function<bool()>& should_stop) {
  if (b.cycles.empty()) return true;
  if (inst.isOneDimensional()) {
    b.tree = optimalTree1D(inst, b.cycles);
    return true;
  }
  auto tree = arborescenceTree(inst, b.cycles, should_stop);
  if (!tree) return false;
  b.tree = std::move(*tree);
  return true;
}

std::vector<Operation> emit(const Instance& inst, const BufferCycles& b) {
  return b.cycles.empty() ? std::vector<Operation>{} : emitSpliceTree(inst, b.cycles, b.tree);
}

// Single-buffer sequence of a subset of the cycles. Empty when stopped.
std::vector<Operation> followCycles(const Instance& inst, const std::vector<Cycle>& subset,
                                    const std::function<bool()>& should_stop) {
  BufferCycles b{subset, {}};
  if (!chain(inst, b, should_stop) || b.cycles.empty()) return {};
  auto ops = emitSpliceTree(inst, b.cycles, b.tree, should_stop);
  return ops ? std::move(*ops) : std::vector<Operation>{};
}

// Cycle groups as lists of cycle indices: 1D by overlapping ranges, otherwise one group.
std::vector<std::vector<int>> groupsOf(const Instance& inst, const std::vector<Cycle>& cycles) {
  std::vector<std::vector<int>> out;
  if (cycles.empty()) return out;
  if (inst.isOneDimensional()) {
    for (const CycleGroup& g : cycleGroups1D(inst, cycles)) out.push_back(g.cycles);
  } else {
    out.emplace_back(cycles.size());
    for (std::size_t i = 0; i < cycles.size(); ++i) out[0][i] = static_cast<int>(i);
  }
  return out;
}

}  // namespace

std::vector<Operation> singleBufferPlan(const Instance& inst,
                                        const std::function<bool()>& should_stop) {
  const auto cycles = nonTrivialCycles(inst, should_stop);
  if (!cycles || (should_stop && should_stop())) return {};
  return followCycles(inst, *cycles, should_stop);
}

std::optional<std::vector<Operation>> sweepPlan(const Instance& inst,
                                                const std::function<bool()>& should_stop) {
  const auto cycles = nonTrivialCycles(inst, should_stop);
  if (!cycles || (should_stop && should_stop())) return std::nullopt;
  return emitSpliceTree(inst, *cycles, sweepTree(*cycles), should_stop);
}

namespace {

// Steps 1-3: the assignment per group and each buffer's chained cycles. Empty when stopped.
std::vector<BufferCycles> assignAndChain(const Instance& inst, int buffers, double ilp_time_limit_s,
                                         bool* assignment_optimal,
                                         const std::function<bool()>& should_stop) {
  if (buffers < 1) throw std::invalid_argument("dp: buffers must be >= 1");
  const auto polled = nonTrivialCycles(inst, should_stop);
  if (!polled) return {};
  const std::vector<Cycle>& cycles = *polled;
  std::vector<BufferCycles> out(buffers);
  bool optimal = true;
  for (const std::vector<int>& group : groupsOf(inst, cycles)) {
    if (should_stop && should_stop()) return {};
    std::vector<std::int64_t> work;
    for (int c : group) work.push_back(cycles[c].size() + 1);
    const BottleneckAssignment a = assignBottleneck(work, buffers, ilp_time_limit_s, should_stop);
    optimal = optimal && a.proved_optimal;
    // group indices ascend by smallest cell, so every buffer's subset stays sorted
    for (std::size_t i = 0; i < group.size(); ++i) out[a.bin[i]].cycles.push_back(cycles[group[i]]);
  }
  if (assignment_optimal) *assignment_optimal = optimal;
  for (BufferCycles& b : out)
    if (!chain(inst, b, should_stop)) return {};
  return out;
}

// Entry refinement: the per-buffer sequences enter their root cycles where cycle following
// for one buffer likes it (the smallest cell in 1D, the cell nearest rest in 2D), which is
// often not where the merge likes it. For one buffer at a time, every entry of each root
// cycle is tried with a full merge and the best kept, in rounds until nothing improves or
// the budget of merge-table rows is spent. Deterministic (no clock). Returns the best merge.
std::vector<Operation> refineEntries(const Instance& inst, std::vector<BufferCycles>& buffers,
                                     std::vector<Operation> best, const DpOptions& options,
                                     const std::function<bool()>& should_stop,
                                     std::uint64_t* rows_used) {
  std::vector<std::vector<Operation>> seqs;
  for (const BufferCycles& b : buffers) seqs.push_back(emit(inst, b));
  double best_d = planDistance(inst, best);
  std::uint64_t used = 0;
  bool improved = true;
  for (int round = 0; improved && round < 8; ++round) {
    improved = false;
    for (std::size_t b = 0; b < buffers.size(); ++b) {
      BufferCycles& buf = buffers[b];
      for (int root : buf.tree.root_order) {
        const int keep = buf.tree.nodes[root].entry;
        int best_entry = keep;
        for (int e = 0; e < buf.cycles[root].size(); ++e) {
          if (e == keep) continue;
          const std::uint64_t rows = mergeTableRows(seqs);
          if (rows > options.refine_rows || used + rows > options.refine_rows || (should_stop && should_stop())) {
            *rows_used = used;
            return best;
          }
          used += rows;
          buf.tree.nodes[root].entry = e;
          seqs[b] = emit(inst, buf);
          auto merged = mergeTaskSequences(inst, seqs, options.memory_budget_bytes, should_stop);
          if (!merged) continue;
          const double d = planDistance(inst, *merged);
          if (d < best_d - 1e-9) best_d = d, best = std::move(*merged), best_entry = e, improved = true;
        }
        buf.tree.nodes[root].entry = best_entry;
        seqs[b] = emit(inst, buf);
      }
    }
  }
  *rows_used = used;
  return best;
}

}  // namespace

std::vector<std::vector<Operation>> dpBufferSequences(const Instance& inst, int buffers,
                                                      double ilp_time_limit_s,
                                                      bool* assignment_optimal,
                                                      const std::function<bool()>& should_stop) {
  const auto chained = assignAndChain(inst, buffers, ilp_time_limit_s, assignment_optimal, should_stop);
  std::vector<std::vector<Operation>> seqs;
  for (const BufferCycles& b : chained) seqs.push_back(emit(inst, b));
  return seqs;
}

DpResult planDp(const Instance& inst, const DpOptions& options,
                const std::function<bool()>& should_stop) {
  if (options.buffers < 0) throw std::invalid_argument("planDp: buffers must be >= 0");
  DpResult r;
  r.buffers_requested = options.buffers == 0 ? inst.buffers() : options.buffers;
  const auto polled = nonTrivialCycles(inst, should_stop);
  if (!polled) {
    r.stopped = true;
    return r;
  }
  const std::vector<Cycle>& cycles = *polled;
  r.cycles = static_cast<int>(cycles.size());
  r.groups = static_cast<int>(groupsOf(inst, cycles).size());
  // more buffers than cycles cannot help: each cycle is served by one buffer
  const int k_useful = std::min<int>(r.buffers_requested, std::max<int>(1, static_cast<int>(cycles.size())));
  for (int k = k_useful; k >= 1; --k) {
    bool optimal = true;
    auto chained = assignAndChain(inst, k, options.ilp_time_limit_s, &optimal, should_stop);
    if (chained.empty()) {
      r.stopped = true;
      return r;
    }
    std::vector<std::vector<Operation>> seqs;
    for (const BufferCycles& b : chained) seqs.push_back(emit(inst, b));
    const std::size_t bytes = mergeTableBytes(seqs);
    if (bytes > options.memory_budget_bytes) continue;  // the documented fallback: fewer buffers
    auto merged = mergeTaskSequences(inst, seqs, options.memory_budget_bytes, should_stop);
    if (!merged) {
      r.stopped = true;
      return r;
    }
    r.merged_distance = planDistance(inst, *merged);
    r.operations = k >= 2 ? refineEntries(inst, chained, std::move(*merged), options, should_stop,
                                          &r.refine_rows_used)
                          : std::move(*merged);
    r.buffers_merged = k;
    r.memory_fallback = k < k_useful;
    r.table_bytes = bytes;
    r.assignment_optimal = optimal;
    return r;
  }
  r.stopped = true;  // unreachable: one buffer needs no table
  return r;
}

namespace {

class DpPlanner final : public Planner {
 public:
  explicit DpPlanner(const PlannerOptions& o)
      : budget_mb_(o.getInt("memory_budget_mb")), fallback_plans_(o.getBool("fallback_plans")) {
    options_.memory_budget_bytes = static_cast<std::size_t>(std::max<std::int64_t>(0, budget_mb_)) << 20;
    options_.ilp_time_limit_s = o.getDouble("ilp_time_limit");
    refine_rows_ = o.getInt("refine_rows");
    options_.refine_rows = static_cast<std::uint64_t>(std::max<std::int64_t>(0, refine_rows_));
    stepping_stone_rows_ = static_cast<double>(o.getInt("stepping_stone_rows"));
  }
  std::string name() const override { return "dp"; }

 protected:
  std::string unsupportedReason(const Instance&) const override {
    if (!(options_.ilp_time_limit_s > 0)) return "option ilp_time_limit: must be positive";
    if (budget_mb_ < 0) return "option memory_budget_mb: must be >= 0";
    if (refine_rows_ < 0) return "option refine_rows: must be >= 0";
    if (stepping_stone_rows_ < 0) return "option stepping_stone_rows: must be >= 0";
    return {};
  }

  // A merge of more than stepping_stone_rows rows takes seconds (k = 4 at 1D m = 1000: 10-20 s
  // here), so the merge of one buffer fewer is offered first: a run stopped during the long merge
  // keeps a merged plan, not the single-buffer one. False when stopped.
  bool offerSteppingStone(const Instance& inst, SolveContext& ctx, const std::function<bool()>& stop) {
    const int k = options_.buffers == 0 ? inst.buffers() : options_.buffers;
    if (k < 3) return true;
    // prod_j (|s_j| + 1) <= ((N + k) / k)^k for k sequences of N tasks in all: most instances
    // need no assignment to tell
    const double n = static_cast<double>(minOperations(inst));
    if (std::pow((n + k) / k, k) <= stepping_stone_rows_) return true;
    const auto seqs = dpBufferSequences(inst, k, options_.ilp_time_limit_s, nullptr, stop);
    if (stop()) return false;
    if (static_cast<double>(mergeTableRows(seqs)) <= stepping_stone_rows_ ||
        mergeTableBytes(seqs) > options_.memory_budget_bytes)
      return true;  // a short merge, or none: planDp falls back to fewer buffers itself
    DpOptions fewer = options_;
    fewer.buffers = k - 1;
    const DpResult r = planDp(inst, fewer, stop);
    if (r.stopped) return false;
    ctx.offer(r.operations);
    ctx.setCounter("stepping_stone_buffers", r.buffers_merged);
    ctx.countIteration();
    return true;
  }

  SolveStatus doSolve(SolveContext& ctx) override {
    const Instance& inst = ctx.instance();
    const auto stop = [&] { return ctx.shouldStopNow(); };
    ctx.countIteration();
    if (fallback_plans_) {
      // the sweep plan first (linear time: a plan in hand), then the single-buffer plan, so dp
      // is never worse than `single`
      const auto sweep = sweepPlan(inst, stop);
      if (!sweep) return SolveStatus::kTimedOut;
      ctx.offer(*sweep);
      if (sweep->empty()) return SolveStatus::kSolved;
      const std::vector<Operation> single = singleBufferPlan(inst, stop);
      if (single.empty()) return SolveStatus::kTimedOut;
      ctx.offer(single);
      ctx.setCounter("single_distance", planDistance(inst, single));
      if (inst.buffers() < 2) {
        ctx.setCounter("buffers_merged", 1);
        return SolveStatus::kSolved;
      }
      ctx.countIteration();
      if (!offerSteppingStone(inst, ctx, stop)) return SolveStatus::kTimedOut;
    }
    // without fallbacks (the paper) the plan is the merge's, even where it loses to `single`;
    // with one buffer the merge of one sequence is the single-buffer plan
    const DpResult r = planDp(inst, options_, stop);
    ctx.setCounter("groups", r.groups);
    if (r.stopped) return SolveStatus::kTimedOut;
    ctx.setCounter("cycles", r.cycles);
    ctx.setCounter("buffers_merged", r.buffers_merged);
    ctx.setCounter("memory_fallback", r.memory_fallback ? 1 : 0);
    ctx.setCounter("merge_table_bytes", static_cast<double>(r.table_bytes));
    ctx.setCounter("merge_distance", r.merged_distance);
    ctx.setCounter("refined_distance", planDistance(inst, r.operations));
    ctx.setCounter("refine_rows_used", static_cast<double>(r.refine_rows_used));
    ctx.setCounter("assignment_optimal", r.assignment_optimal ? 1 : 0);
    ctx.offer(r.operations);
    return SolveStatus::kSolved;
  }

 private:
  std::int64_t budget_mb_, refine_rows_ = 0;
  double stepping_stone_rows_ = 0;
  bool fallback_plans_;
  DpOptions options_;
};

}  // namespace

std::vector<OptionSpec> dpOptionSpecs() {
  return {
      {"memory_budget_mb", OptionType::kInt, "512",
       "merge table limit in MiB; past it dp merges one buffer fewer (down to one)"},
      {"ilp_time_limit", OptionType::kDouble, "1", "seconds per cycle-assignment ILP (GLPK)"},
      {"refine_rows", OptionType::kInt, "2000000",
       "ours: merge-table rows the root-entry refinement may spend (0: no refinement)", "0"},
      {"stepping_stone_rows", OptionType::kInt, "50000000",
       "ours, with fallback_plans: a merge of k >= 3 buffers over more table rows (seconds) is "
       "preceded by the plan of k - 1 buffers"},
      {"fallback_plans", OptionType::kBool, "true",
       "ours: offer the sweep and single-buffer plans before the merge (a plan in hand early; "
       "never worse than single)",
       "false"},
      profileOptionSpec(),
  };
}

std::unique_ptr<Planner> makeDpPlanner(const PlannerOptions& options) {
  return std::make_unique<DpPlanner>(options);
}

}  // namespace rearrange::lattice
