// MCTS-MBLR search loop (see mcts.h).
#include "rearrange/lattice/mcts.h"

#include <cmath>
#include <limits>
#include <optional>

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/dp.h"
#include "lattice/mcts_state.h"
#include "rearrange/lattice/structure.h"

namespace rearrange::lattice {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Node {
  Operation action;  // the edge from the parent
  double w = 0;      // summed cost of rollouts through here
  double n = 0;      // visits
  bool initialised = false;
  std::vector<Operation> untried;
  std::vector<int> children;
};

class MctsPlanner final : public Planner {
 public:
  explicit MctsPlanner(const PlannerOptions& o)
      : max_iterations_(o.getInt("max_iterations")), exploration_(o.getDouble("exploration")),
        max_nodes_(o.getInt("max_nodes")), rollout_greedy_(o.getDouble("rollout_greedy")),
        warm_start_(o.getBool("warm_start")), commit_steps_(o.getBool("commit_steps")),
        step_iterations_(o.getInt("step_iterations")) {}
  std::string name() const override { return "mcts"; }

 protected:
  std::string unsupportedReason(const Instance&) const override {
    if (max_iterations_ < 0) return "option max_iterations: must be >= 0";
    if (!(exploration_ >= 0)) return "option exploration: must be >= 0";
    if (max_nodes_ < 1) return "option max_nodes: must be >= 1";
    if (!(rollout_greedy_ >= 0 && rollout_greedy_ <= 1)) return "option rollout_greedy: must be in [0, 1]";
    if (step_iterations_ < 1) return "option step_iterations: must be >= 1";
    return {};
  }

  SolveStatus doSolve(SolveContext& ctx) override {
    const Instance& inst = ctx.instance();
    if (warm_start_) {
      // cheapest first, each stage polls the stop: sweep, then dp's merge, then single
      const auto stop = [&] { return ctx.shouldStopNow(); };
      const auto sweep = sweepPlan(inst, stop);
      if (sweep) ctx.offer(*sweep);
      const DpResult dp = planDp(inst, DpOptions{}, stop);
      if (!dp.stopped) ctx.offer(dp.operations);
      const std::vector<Operation> single = singleBufferPlan(inst, stop);
      if (!single.empty()) ctx.offer(single);
    }
    tree_.assign(1, Node{});
    best_rollout_ = kInf;
    const SolveStatus status = commit_steps_ ? committedSteps(ctx) : anytimeTree(ctx);
    ctx.setCounter("nodes", static_cast<double>(tree_.size()));
    ctx.setCounter("best_rollout_cost", best_rollout_);
    return status;
  }

 private:
  // Ours: one tree from the start; every rollout is a complete plan and each better one is
  // offered, so the planner is anytime.
  SolveStatus anytimeTree(SolveContext& ctx) {
    const MctsState start(ctx.instance());
    int improvements = 0;
    for (std::int64_t it = 0; max_iterations_ == 0 || it < max_iterations_; ++it) {
      if (ctx.shouldStop()) break;
      ctx.countIteration();
      ops_.clear();
      const std::optional<double> dist = iterate(ctx, 0, start);
      if (!dist) break;
      const double cost = planCost(ctx.instance(), ops_.size(), *dist);
      backPropagate(cost);
      if (ctx.offer(ops_)) ++improvements;
    }
    ctx.setCounter("mcts_improvements", improvements);
    return max_iterations_ > 0 && !ctx.shouldStop() ? SolveStatus::kSolved : SolveStatus::kTimedOut;
  }

  // The paper: step_iterations rollouts from the current state, then the child of least mean
  // cost is committed and becomes the root (its subtree kept), until the goal. The plan is the
  // committed sequence; a run stopped before the goal has none (the paper's unfinished trial).
  SolveStatus committedSteps(SolveContext& ctx) {
    const Instance& inst = ctx.instance();
    MctsState state(inst);
    std::vector<Operation> committed;
    double committed_dist = 0;
    int root = 0;
    std::int64_t rollouts = 0;
    while (!state.solved()) {
      // the tree is bounded: past max_nodes it starts again from the current state
      if (static_cast<std::int64_t>(tree_.size()) >= max_nodes_) tree_.assign(1, Node{}), root = 0;
      for (std::int64_t k = 0; k < step_iterations_; ++k) {
        if (ctx.shouldStop() || (max_iterations_ > 0 && rollouts >= max_iterations_))
          return SolveStatus::kTimedOut;
        ctx.countIteration();
        ++rollouts;
        ops_.clear();
        const std::optional<double> dist = iterate(ctx, root, state);
        if (!dist) return SolveStatus::kTimedOut;
        backPropagate(planCost(inst, committed.size() + ops_.size(), committed_dist + *dist));
      }
      const int next = leastMeanCostChild(root);
      Operation op;
      if (next >= 0) {
        op = tree_[next].action;
        root = next;
      } else {
        // a root the full tree could not expand: the rollout policy's nearest productive action
        state.productiveActions(choices_);
        op = nearestChoice(inst, state.arm());
        tree_.assign(1, Node{}), root = 0;
      }
      committed_dist += state.apply(op);
      committed.push_back(op);
      ctx.setCounter("committed_steps", static_cast<double>(committed.size()));
    }
    ctx.offer(committed);
    return SolveStatus::kSolved;
  }

  // One iteration from `root` (whose state is `root_state`): selection and expansion, then a
  // rollout with productive actions to the goal. The operations after root_state go to ops_,
  // the visited nodes to path_; returns their travel with the way back to rest, nullopt when
  // stopped. A rollout on a large lattice takes up to 2m steps of O(m) each, so the stop is
  // polled at every step and an interrupted rollout is dropped.
  std::optional<double> iterate(SolveContext& ctx, int root, const MctsState& root_state) {
    const Instance& inst = ctx.instance();
    MctsState s = root_state;
    path_.assign(1, root);
    double dist = 0;
    const auto step = [&](const Operation& op) {
      dist += s.apply(op);
      ops_.push_back(op);
    };
    for (int node = root; !s.solved();) {
      if (ctx.shouldStopNow()) return std::nullopt;
      if (!tree_[node].initialised) {
        s.actions(tree_[node].untried);
        tree_[node].initialised = true;
      }
      if (!tree_[node].untried.empty() && static_cast<std::int64_t>(tree_.size()) < max_nodes_) {
        auto& untried = tree_[node].untried;
        const std::size_t i = uniformIndex(ctx.rng(), untried.size());
        const Operation a = untried[i];
        untried[i] = untried.back();
        untried.pop_back();
        const int child = static_cast<int>(tree_.size());
        tree_[node].children.push_back(child);
        tree_.emplace_back();
        tree_.back().action = a;
        step(a);
        path_.push_back(child);
        break;
      }
      if (tree_[node].children.empty()) break;
      // costs are normalised by the best plan, or in committed steps (which offer none before
      // the end) by the best rollout
      node = select(node, commit_steps_ ? best_rollout_ : ctx.bestCost());
      step(tree_[node].action);
      path_.push_back(node);
    }
    while (!s.solved()) {
      if (ctx.shouldStopNow()) return std::nullopt;
      s.productiveActions(choices_);
      const std::size_t pick = uniform01(ctx.rng()) < rollout_greedy_ ? nearestIndex(inst, s.arm())
                                                                      : uniformIndex(ctx.rng(), choices_.size());
      step(choices_[pick]);
    }
    return dist + cellDistance(inst, s.arm(), kRestCell);
  }

  static double planCost(const Instance& inst, std::size_t operations, double dist) {
    return inst.pickSwapCost() * static_cast<double>(operations) + inst.travelCost() * dist;
  }

  void backPropagate(double cost) {
    for (int id : path_) tree_[id].w += cost, tree_[id].n += 1;
    if (cost < best_rollout_) best_rollout_ = cost;
  }

  // The first of choices_ nearest to the arm.
  std::size_t nearestIndex(const Instance& inst, int arm) const {
    std::size_t pick = 0;
    double best_d = kInf;
    for (std::size_t i = 0; i < choices_.size(); ++i) {
      const double d = cellDistance(inst, arm, choices_[i].cell);
      if (d < best_d) best_d = d, pick = i;
    }
    return pick;
  }
  Operation nearestChoice(const Instance& inst, int arm) const { return choices_[nearestIndex(inst, arm)]; }

  // The visited child of least mean cost (the first on ties); -1 when there is none.
  int leastMeanCostChild(int node) const {
    int arg = -1;
    double best = kInf;
    for (int c : tree_[node].children)
      if (tree_[c].n > 0 && tree_[c].w / tree_[c].n < best) best = tree_[c].w / tree_[c].n, arg = c;
    return arg;
  }

  // Eq. 3 on normalised costs; children all visited (a node is fully expanded first).
  int select(int node, double best) const {
    const double scale = best > 0 && best < kInf ? 1.0 / best : 1.0;
    const double log_n = std::log(std::max(1.0, tree_[node].n));
    int arg = tree_[node].children.front();
    double best_score = kInf;
    for (int c : tree_[node].children) {
      const double score = tree_[c].w / tree_[c].n * scale - exploration_ * std::sqrt(log_n / tree_[c].n);
      if (score < best_score) best_score = score, arg = c;
    }
    return arg;
  }

  std::int64_t max_iterations_;
  double exploration_;
  std::int64_t max_nodes_;
  double rollout_greedy_;
  bool warm_start_;
  bool commit_steps_;
  std::int64_t step_iterations_;
  // the search's state, reset by every solve
  std::vector<Node> tree_;
  std::vector<int> path_;
  std::vector<Operation> ops_, choices_;
  double best_rollout_ = kInf;
};

}  // namespace

std::vector<OptionSpec> mctsOptionSpecs() {
  return {
      {"max_iterations", OptionType::kInt, "3000",
       "rollouts; 0: until the time limit (commit_steps: until the committed plan is complete)", "0"},
      {"exploration", OptionType::kDouble, "0.5", "C of the selection rule (eq. 3), costs normalised"},
      {"max_nodes", OptionType::kInt, "200000", "tree size limit; past it rollouts start at leaves"},
      {"rollout_greedy", OptionType::kDouble, "0.5", "probability a rollout step takes the nearest action"},
      {"warm_start", OptionType::kBool, "true", "ours: offer dp's plan first (search must beat it)", "false"},
      {"commit_steps", OptionType::kBool, "false",
       "commit one decision per step_iterations rollouts, the plan being the committed sequence "
       "(false, ours: one anytime tree, every better rollout offered)",
       "true"},
      {"step_iterations", OptionType::kInt, "100", "rollouts per committed decision (commit_steps)"},
      profileOptionSpec(),
  };
}

std::unique_ptr<Planner> makeMctsPlanner(const PlannerOptions& options) {
  return std::make_unique<MctsPlanner>(options);
}

}  // namespace rearrange::lattice
