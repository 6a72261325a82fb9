// The registered planners built on TrlbSolver: `trlb` (one run, its first plan) and `itrlb`
// (Iterative TRLB: fresh runs until the limit, the cheapest plan under the robot's cost model).
#include <string>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/trlb.h"

namespace rearrange::tabletop {
namespace {

std::vector<OptionSpec> commonSpecs() {
  return {
      {"buffer_samples", OptionType::kInt, "11", "fresh samples per buffer and round"},
      {"buffer_rounds", OptionType::kInt, "100", "retries of the whole buffer set per step"},
      {"node_tolerance", OptionType::kDouble, "0.001",
       "arrangements closer than this (L2, fraction of the longer table side) are one tree node"},
      {"post_process", OptionType::kBool, "true", "drop null moves, merge consecutive moves"},
      {"merge_repeated", OptionType::kBool, "true",
       "ours: two moves of one object with others between become one where valid and no dearer",
       "false"},
      {"dfs_states", OptionType::kInt, "3000",
       "primitive-plan search states (dead ends met included) per component and buffer limit "
       "(0: exact RBM)"},
      {"dfs_retries", OptionType::kInt, "8",
       "ours: further primitive-plan searches at the final limit, fewest buffered objects kept",
       "0"},
  };
}

TrlbOptions readOptions(const PlannerOptions& o, const std::string& planner) {
  TrlbOptions t;
  auto positive = [&](const char* name) {
    const std::int64_t v = o.getInt(name);
    if (v < 1 || v > 1000000)
      throw InputError("--option " + std::string(name) + ": must be in [1, 1000000] for " +
                       planner + ", got " + std::to_string(v));
    return static_cast<int>(v);
  };
  t.buffer_samples = positive("buffer_samples");
  t.buffer_rounds = positive("buffer_rounds");
  t.node_tolerance = o.getDouble("node_tolerance");
  if (!(t.node_tolerance >= 0 && t.node_tolerance < 1))
    throw InputError("--option node_tolerance: must be in [0, 1) for " + planner + ", got " +
                     std::to_string(t.node_tolerance));
  t.post_process = o.getBool("post_process");
  t.merge_repeated = o.getBool("merge_repeated");
  const std::int64_t states = o.getInt("dfs_states");
  if (states < 0)
    throw InputError("--option dfs_states: must be >= 0 for " + planner + ", got " +
                     std::to_string(states));
  t.dfs_states_per_limit = static_cast<std::size_t>(states);
  const std::int64_t retries = o.getInt("dfs_retries");
  if (retries < 0 || retries > 1000)
    throw InputError("--option dfs_retries: must be in [0, 1000] for " + planner + ", got " +
                     std::to_string(retries));
  t.dfs_retries = static_cast<int>(retries);
  return t;
}

void recordRun(SolveContext& ctx, const TrlbResult& r) {
  for (std::uint64_t k = 0; k < r.iterations; ++k) ctx.countIteration();
  ctx.addCounter("tree_nodes", static_cast<double>(r.tree_nodes));
  ctx.addCounter("buffer_failures", static_cast<double>(r.buffer_failures));
  ctx.addCounter("dfs_states", static_cast<double>(r.dfs_states));
  ctx.addCounter("pair_tests", static_cast<double>(r.pair_tests));
  ctx.addCounter("search_children", static_cast<double>(r.search_children));
  ctx.addCounter("buffer_tests", static_cast<double>(r.buffer_tests));
}

class TrlbPlanner : public Planner {
 public:
  explicit TrlbPlanner(TrlbOptions options) : options_(options) {}
  std::string name() const override { return "trlb"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override {
    TrlbSolver solver(ctx.instance(), options_);
    TrlbResult r;
    const TrlbStatus status = solver.solve(ctx.termination(), ctx.rng(), r, ctx.iterations());
    recordRun(ctx, r);
    ctx.setCounter("running_buffer", r.running_buffer);
    if (status == TrlbStatus::kSolved) {
      ctx.offer(r.actions);
      return SolveStatus::kSolved;
    }
    if (status == TrlbStatus::kInfeasible) {
      ctx.setMessage(r.message);
      return SolveStatus::kInfeasible;
    }
    return SolveStatus::kTimedOut;
  }

 private:
  TrlbOptions options_;
};

class IterativeTrlbPlanner : public Planner {
 public:
  IterativeTrlbPlanner(TrlbOptions options, std::int64_t max_runs)
      : options_(options), max_runs_(max_runs) {}
  std::string name() const override { return "itrlb"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override {
    TrlbSolver solver(ctx.instance(), options_);
    TrlbResult r;
    const double bound = lowerBound(ctx.instance());
    std::int64_t runs = 0;
    while (!ctx.shouldStop()) {
      // each run continues the same generator: fresh random choices, still deterministic
      const TrlbStatus status = solver.solve(ctx.termination(), ctx.rng(), r, ctx.iterations());
      recordRun(ctx, r);
      if (status == TrlbStatus::kInfeasible) {
        ctx.setMessage(r.message);
        return SolveStatus::kInfeasible;
      }
      if (status == TrlbStatus::kTimedOut) break;
      ++runs;
      ctx.offer(r.actions);
      ctx.setCounter("runs", static_cast<double>(runs));
      // nothing beats the lower bound (and the empty plan costs no iterations)
      if (r.actions.empty() || ctx.bestCost() <= bound * (1 + 1e-12)) return SolveStatus::kSolved;
      if (max_runs_ > 0 && runs >= max_runs_) return SolveStatus::kSolved;
    }
    return ctx.hasSolution() ? SolveStatus::kSolved : SolveStatus::kTimedOut;
  }

 private:
  TrlbOptions options_;
  std::int64_t max_runs_;
};

}  // namespace

TrlbOptions TrlbOptions::paper() {
  TrlbOptions t;
  t.merge_repeated = false;
  t.dfs_retries = 0;
  return t;
}

std::vector<OptionSpec> trlbOptionSpecs() { return withProfile(commonSpecs()); }

std::vector<OptionSpec> iterativeTrlbOptionSpecs() {
  std::vector<OptionSpec> specs = commonSpecs();
  specs.push_back(
      {"max_runs", OptionType::kInt, "0", "stop after this many plans (0: until the limit)"});
  return withProfile(std::move(specs));
}

std::unique_ptr<Planner> makeTrlbPlanner(const PlannerOptions& options) {
  return std::make_unique<TrlbPlanner>(readOptions(options, "trlb"));
}

std::unique_ptr<Planner> makeIterativeTrlbPlanner(const PlannerOptions& options) {
  const std::int64_t max_runs = options.getInt("max_runs");
  if (max_runs < 0)
    throw InputError("--option max_runs: must be >= 0 for itrlb, got " + std::to_string(max_runs));
  return std::make_unique<IterativeTrlbPlanner>(readOptions(options, "itrlb"), max_runs);
}

}  // namespace rearrange::tabletop
