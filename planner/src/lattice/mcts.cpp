// MCTS-MBLR search loop (see mcts.h).
#include "rearrange/lattice/mcts.h"

#include <cmath>
#include <limits>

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
        warm_start_(o.getBool("warm_start")) {}
  std::string name() const override { return "mcts"; }

 protected:
  std::string unsupportedReason(const Instance&) const override {
    if (max_iterations_ < 0) return "option max_iterations: must be >= 0";
    if (!(exploration_ >= 0)) return "option exploration: must be >= 0";
    if (max_nodes_ < 1) return "option max_nodes: must be >= 1";
    if (!(rollout_greedy_ >= 0 && rollout_greedy_ <= 1)) return "option rollout_greedy: must be in [0, 1]";
    return {};
  }

  SolveStatus doSolve(SolveContext& ctx) override {
    const Instance& inst = ctx.instance();
    const double cp = inst.pickSwapCost(), ct = inst.travelCost();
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
    std::vector<Node> tree(1);
    std::vector<int> path;
    std::vector<Operation> ops, choices;
    double best_rollout = kInf;
    int improvements = 0;
    for (std::int64_t it = 0; max_iterations_ == 0 || it < max_iterations_; ++it) {
      if (ctx.shouldStop()) break;
      ctx.countIteration();
      MctsState s(inst);
      ops.clear();
      path.assign(1, 0);
      double dist = 0;
      const auto step = [&](const Operation& op) {
        dist += s.apply(op);
        ops.push_back(op);
      };
      // selection and expansion; a rollout on a large lattice takes up to 2m steps of O(m)
      // each, so the stop is polled at every step and an interrupted rollout is dropped
      bool stopped = false;
      for (int node = 0; !s.solved();) {
        if (ctx.shouldStopNow()) {
          stopped = true;
          break;
        }
        if (!tree[node].initialised) {
          s.actions(tree[node].untried);
          tree[node].initialised = true;
        }
        if (!tree[node].untried.empty() && static_cast<std::int64_t>(tree.size()) < max_nodes_) {
          auto& untried = tree[node].untried;
          const std::size_t i = uniformIndex(ctx.rng(), untried.size());
          const Operation a = untried[i];
          untried[i] = untried.back();
          untried.pop_back();
          const int child = static_cast<int>(tree.size());
          tree[node].children.push_back(child);
          tree.emplace_back();
          tree.back().action = a;
          step(a);
          path.push_back(child);
          break;
        }
        if (tree[node].children.empty()) break;
        node = select(tree, node, ctx.bestCost());
        step(tree[node].action);
        path.push_back(node);
      }
      // rollout with productive actions to the goal
      while (!stopped && !s.solved()) {
        if (ctx.shouldStopNow()) {
          stopped = true;
          break;
        }
        s.productiveActions(choices);
        std::size_t pick = 0;
        if (uniform01(ctx.rng()) < rollout_greedy_) {
          double best_d = kInf;
          for (std::size_t i = 0; i < choices.size(); ++i) {
            const double d = cellDistance(inst, s.arm(), choices[i].cell);
            if (d < best_d) best_d = d, pick = i;
          }
        } else {
          pick = uniformIndex(ctx.rng(), choices.size());
        }
        step(choices[pick]);
      }
      if (stopped) break;
      dist += cellDistance(inst, s.arm(), kRestCell);
      const double cost = cp * static_cast<double>(ops.size()) + ct * dist;
      for (int id : path) tree[id].w += cost, tree[id].n += 1;
      if (cost < best_rollout) best_rollout = cost;
      if (ctx.offer(ops)) ++improvements;
    }
    ctx.setCounter("nodes", static_cast<double>(tree.size()));
    ctx.setCounter("mcts_improvements", improvements);
    ctx.setCounter("best_rollout_cost", best_rollout);
    return max_iterations_ > 0 && !ctx.shouldStop() ? SolveStatus::kSolved : SolveStatus::kTimedOut;
  }

 private:
  // Eq. 3 on normalised costs; children all visited (a node is fully expanded first).
  int select(const std::vector<Node>& tree, int node, double best) const {
    const double scale = best > 0 && best < kInf ? 1.0 / best : 1.0;
    const double log_n = std::log(std::max(1.0, tree[node].n));
    int arg = tree[node].children.front();
    double best_score = kInf;
    for (int c : tree[node].children) {
      const double score = tree[c].w / tree[c].n * scale - exploration_ * std::sqrt(log_n / tree[c].n);
      if (score < best_score) best_score = score, arg = c;
    }
    return arg;
  }

  std::int64_t max_iterations_;
  double exploration_;
  std::int64_t max_nodes_;
  double rollout_greedy_;
  bool warm_start_;
};

}  // namespace

std::vector<OptionSpec> mctsOptionSpecs() {
  return {
      {"max_iterations", OptionType::kInt, "3000", "rollouts; 0: until the time limit"},
      {"exploration", OptionType::kDouble, "0.5", "C of the selection rule (eq. 3), costs normalised"},
      {"max_nodes", OptionType::kInt, "200000", "tree size limit; past it rollouts start at leaves"},
      {"rollout_greedy", OptionType::kDouble, "0.5", "probability a rollout step takes the nearest action"},
      {"warm_start", OptionType::kBool, "true", "offer dp's plan first (search must beat it)"},
  };
}

std::unique_ptr<Planner> makeMctsPlanner(const PlannerOptions& options) {
  return std::make_unique<MctsPlanner>(options);
}

}  // namespace rearrange::lattice
