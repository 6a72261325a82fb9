// MCTS baseline with the robot configuration in the state; see mcts.h.
#include "rearrange/tabletop/mcts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/sampling.h"

namespace rearrange::tabletop {
namespace {

struct MctsOptions {
  double exploration = 1.5;
  double discount = 0.9;
  double goal_reward = 0.7;
  std::int64_t max_depth = 0;  // 0: 2n + 2
  std::size_t max_nodes = 500000;
  int buffer_attempts = 20;
  // progressive widening: a node visited N times may hold widening_k * N^widening_alpha
  // children; 0: off (one sampled pose per object per node, the paper's MCTS)
  double widening_k = 1;
  double widening_alpha = 0.5;
};

// Children of a node: the expansion's children are contiguous from first_child (num_base of
// them, in the order the actions were listed); children added by widening follow, linked by
// next_sibling from the last one.
struct TreeNode {
  std::int32_t parent = -1;
  std::int32_t first_child = -1;
  std::int32_t last_child = -1;
  std::int32_t next_sibling = -1;
  std::int32_t num_children = 0;
  std::int32_t num_base = 0;
  std::int32_t widen_cursor = 0;  // the next base child whose object widening samples again
  std::int32_t object = -1;  // moved object index; -1 at the root
  // a move to a sampled buffer pose: the object whose goal the pose keeps clear (-1: none)
  std::int32_t clears = -1;
  bool buffer = false;
  Vec2 from{0, 0}, to{0, 0};
  double g = 0;  // cost from the root
  std::uint32_t visits = 0;
  double value = 0;
  std::int32_t depth = 0;
  bool expanded = false;
  bool terminal = false;
};

// A candidate action of the tree: object to `to`; a buffer move samples its pose clear of
// `clears`'s goal (-1: of no goal).
struct Act {
  int object = -1;
  Vec2 to{0, 0};
  int clears = -1;
  bool buffer = false;
};

// The working state while descending and rolling out: poses, robot, cost, goal counters.
struct State {
  Arrangement pose;
  std::vector<char> at_goal;
  std::vector<int> goal_blockers;  // k -> objects overlapping k's goal now
  Vec2 robot{0, 0};
  double g = 0;
  int away = 0;
  int depth = 0;
  int last = -1;
};

class MctsPlanner : public Planner {
 public:
  explicit MctsPlanner(MctsOptions o) : opt_(o) {}
  std::string name() const override { return "mcts"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override;

 private:
  // false when stopped midway (the state is then unusable)
  bool reset(State& s) const;
  bool stopNow() const { return ctx_ && ctx_->shouldStopNow(); }
  void apply(State& s, int k, const Vec2& to) const;
  bool goalFree(const State& s, int k) const { return s.goal_blockers[k] == 0; }
  // a free pose for j clear of every other object and of `avoid` (k's goal; k < 0: none)
  bool samplePose(const State& s, int j, int k, Rng& rng, Vec2& out) const;
  int randomBlocker(const State& s, int k, Rng& rng) const;
  // the candidate actions of the tree at s
  void actions(const State& s, Rng& rng, std::vector<Act>& out) const;
  // progressive widening at node v (s is its state): while it holds fewer children than
  // widening_k * visits^widening_alpha, one more sampled pose for the object of one of its
  // buffer children, taken in turn (one per visit; counted when the sample or the tree fails)
  void widen(std::vector<TreeNode>& tree, std::int32_t v, const State& s, Rng& rng);
  double reward(const State& s) const;

  MctsOptions opt_;
  const Instance* inst_ = nullptr;
  const SolveContext* ctx_ = nullptr;
  std::unique_ptr<TravelModel> tc_;
  double scale_ = 1;
  int max_depth_ = 0;
  mutable std::vector<int> scratch_;
  double widened_ = 0, widening_failed_ = 0, widening_full_ = 0;
};

bool MctsPlanner::reset(State& s) const {
  const Instance& in = *inst_;
  const std::size_t n = in.size();
  s.pose = in.startArrangement();
  s.at_goal.assign(n, 0);
  s.goal_blockers.assign(n, 0);
  s.away = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // O(n) per object: on thousands of objects the reset alone outlasts a short limit
    if ((k & 63) == 63 && stopNow()) return false;
    s.at_goal[k] = samePose(s.pose[k], in.disk(k).goal);
    if (!s.at_goal[k]) ++s.away;
    for (std::size_t j = 0; j < n; ++j)
      if (j != k && disksCollide(in.disk(k).goal, in.radius(k), s.pose[j], in.radius(j))) ++s.goal_blockers[k];
  }
  s.robot = in.robot().start;
  s.g = 0;
  s.depth = 0;
  s.last = -1;
  return true;
}

void MctsPlanner::apply(State& s, int k, const Vec2& to) const {
  const Instance& in = *inst_;
  const std::size_t n = in.size();
  const Vec2 from = s.pose[k];
  // goal blockers: k leaves `from`, arrives at `to`
  for (std::size_t i = 0; i < n; ++i) {
    if (static_cast<int>(i) == k) continue;
    const Vec2& goal = in.disk(i).goal;
    const double r = in.radius(i);
    if (disksCollide(goal, r, from, in.radius(k))) --s.goal_blockers[i];
    if (disksCollide(goal, r, to, in.radius(k))) ++s.goal_blockers[i];
  }
  s.g += in.manipulationCost() + (*tc_)(s.robot, from) + (*tc_)(from, to);
  s.robot = to;
  s.pose[k] = to;
  const bool now = samePose(to, in.disk(k).goal);
  s.away += (s.at_goal[k] ? 1 : 0) - (now ? 1 : 0);
  s.at_goal[k] = now;
  s.last = k;
  ++s.depth;
}

bool MctsPlanner::samplePose(const State& s, int j, int k, Rng& rng, Vec2& out) const {
  const Instance& in = *inst_;
  const double r = in.radius(j);
  for (int a = 0; a < opt_.buffer_attempts; ++a) {
    const Vec2 p = sampleOnTable(in.table(), r, rng);
    if (k >= 0 && disksCollide(p, r, in.disk(k).goal, in.radius(k))) continue;
    bool free = true;
    for (std::size_t i = 0; i < in.size() && free; ++i)
      if (static_cast<int>(i) != j && disksCollide(p, r, s.pose[i], in.radius(i))) free = false;
    if (free) {
      out = p;
      return true;
    }
  }
  return false;
}

int MctsPlanner::randomBlocker(const State& s, int k, Rng& rng) const {
  const Instance& in = *inst_;
  scratch_.clear();
  int fallback = -1;
  for (std::size_t j = 0; j < in.size(); ++j) {
    if (static_cast<int>(j) == k || !disksCollide(in.disk(k).goal, in.radius(k), s.pose[j], in.radius(j))) continue;
    if (static_cast<int>(j) == s.last) fallback = static_cast<int>(j);
    else scratch_.push_back(static_cast<int>(j));
  }
  if (scratch_.empty()) return fallback;
  return scratch_[uniformIndex(rng, scratch_.size())];
}

void MctsPlanner::actions(const State& s, Rng& rng, std::vector<Act>& out) const {
  const Instance& in = *inst_;
  out.clear();
  for (std::size_t kk = 0; kk < in.size(); ++kk) {
    // each object may sample poses against all others; the caller checks the stop after
    if ((kk & 15) == 15 && stopNow()) return;
    const int k = static_cast<int>(kk);
    if (s.at_goal[k] || k == s.last) continue;
    if (goalFree(s, k)) {
      out.push_back({k, in.disk(k).goal, -1, false});
      continue;
    }
    Vec2 p;
    const int j = randomBlocker(s, k, rng);
    if (j >= 0 && samplePose(s, j, k, rng, p)) out.push_back({j, p, k, true});
    else if (samePose(s.pose[k], in.disk(k).start) && samplePose(s, k, -1, rng, p))
      out.push_back({k, p, -1, true});
  }
}

void MctsPlanner::widen(std::vector<TreeNode>& tree, std::int32_t v, const State& s, Rng& rng) {
  if (opt_.widening_k <= 0) return;
  TreeNode& nd = tree[v];
  const double allowed =
      opt_.widening_k * std::pow(static_cast<double>(nd.visits), opt_.widening_alpha);
  if (static_cast<double>(nd.num_children) >= allowed || nd.widen_cursor < 0) return;
  // the next base child that moves an object to a buffer, in turn
  std::int32_t base = -1;
  for (std::int32_t i = 0; i < nd.num_base && base < 0; ++i) {
    const std::int32_t c = nd.first_child + (nd.widen_cursor + i) % nd.num_base;
    if (tree[c].buffer) base = c;
  }
  if (base < 0) {
    nd.widen_cursor = -1;  // only goal moves here: nothing to sample again
    return;
  }
  nd.widen_cursor = (base - nd.first_child + 1) % nd.num_base;
  if (tree.size() + 1 > opt_.max_nodes) {
    ++widening_full_;
    return;
  }
  const int j = tree[base].object;
  const int clears = tree[base].clears;
  Vec2 p;
  if (!samplePose(s, j, clears, rng, p)) {
    ++widening_failed_;
    return;
  }
  TreeNode ch;
  ch.parent = v;
  ch.object = j;
  ch.clears = clears;
  ch.buffer = true;
  ch.from = s.pose[j];
  ch.to = p;
  ch.depth = nd.depth + 1;
  ch.g = s.g + inst_->manipulationCost() + (*tc_)(s.robot, ch.from) + (*tc_)(ch.from, p);
  const std::int32_t id = static_cast<std::int32_t>(tree.size());
  tree.push_back(ch);  // invalidates nd
  tree[tree[v].last_child].next_sibling = id;
  tree[v].last_child = id;
  ++tree[v].num_children;
  ++widened_;
}

double MctsPlanner::reward(const State& s) const {
  const double n = static_cast<double>(inst_->size());
  const double goals = n - s.away;
  const double score = opt_.goal_reward * goals + (s.away == 0 ? opt_.goal_reward * n : 0.0) - s.g / scale_;
  return std::pow(opt_.discount, s.depth) * score / (2.0 * opt_.goal_reward * std::max(1.0, n));
}

SolveStatus MctsPlanner::doSolve(SolveContext& ctx) {
  const Instance& in = ctx.instance();
  inst_ = &in;
  ctx_ = &ctx;
  tc_ = std::make_unique<TravelModel>(in);
  scale_ = std::max(in.table().width, in.table().height);
  const int n = static_cast<int>(in.size());
  max_depth_ = opt_.max_depth > 0 ? static_cast<int>(opt_.max_depth) : 2 * n + 2;
  Rng& rng = ctx.rng();

  State s;
  if (!reset(s)) return SolveStatus::kTimedOut;
  if (s.away == 0) {
    ctx.offer({});
    return SolveStatus::kSolved;
  }
  std::vector<TreeNode> tree(1);
  tree.reserve(std::min<std::size_t>(opt_.max_nodes, 1 << 16));
  std::vector<Act> acts;
  widened_ = widening_failed_ = widening_full_ = 0;
  std::vector<std::int32_t> path;
  std::vector<Action> plan;
  double tree_full = 0, rollouts_complete = 0;

  auto appendAction = [&](int k, const Vec2& from, const Vec2& to) {
    plan.push_back({in.disk(k).id, from, to});
  };

  while (!ctx.shouldStop()) {
    ctx.countIteration();
    if (!reset(s)) break;
    plan.clear();
    path.assign(1, 0);
    // selection by UCB, replaying the moves on the working state
    std::int32_t v = 0;
    bool stopped = false;
    while (tree[v].expanded && !tree[v].terminal && tree[v].num_children > 0) {
      if (ctx.shouldStopNow()) {
        stopped = true;
        break;
      }
      widen(tree, v, s, rng);
      const TreeNode& nd = tree[v];
      std::int32_t best = -1;
      double best_score = -std::numeric_limits<double>::infinity();
      const double log_n = std::log(static_cast<double>(std::max<std::uint32_t>(nd.visits, 1)));
      for (std::int32_t c = nd.first_child; c >= 0; c = tree[c].next_sibling) {
        const TreeNode& ch = tree[c];
        const double score = ch.visits == 0 ? std::numeric_limits<double>::infinity()
                                            : ch.value / ch.visits + opt_.exploration * std::sqrt(log_n / ch.visits);
        if (score > best_score) {
          best_score = score;
          best = c;
        }
      }
      v = best;
      appendAction(tree[v].object, tree[v].from, tree[v].to);
      apply(s, tree[v].object, tree[v].to);
      path.push_back(v);
    }
    if (stopped) break;
    // expansion: all actions of the leaf become children
    if (!tree[v].terminal && !tree[v].expanded && (tree[v].visits > 0 || v == 0)) {
      tree[v].expanded = true;
      if (s.away == 0 || s.depth >= max_depth_) {
        tree[v].terminal = true;
      } else {
        actions(s, rng, acts);
        if (ctx.shouldStopNow()) {
          tree[v].expanded = false;  // the action list may be cut short
          break;
        }
        if (acts.empty()) tree[v].terminal = true;
        else if (tree.size() + acts.size() > opt_.max_nodes) {
          tree[v].expanded = false;  // the tree is full: roll out from here instead
          ++tree_full;
        } else {
          const std::int32_t first = static_cast<std::int32_t>(tree.size());
          const std::int32_t count = static_cast<std::int32_t>(acts.size());
          tree[v].first_child = first;
          tree[v].last_child = first + count - 1;
          tree[v].num_children = tree[v].num_base = count;
          for (const Act& a : acts) {
            TreeNode ch;
            ch.parent = v;
            ch.object = a.object;
            ch.clears = a.clears;
            ch.buffer = a.buffer;
            ch.from = s.pose[a.object];
            ch.to = a.to;
            ch.depth = tree[v].depth + 1;
            const std::int32_t id = static_cast<std::int32_t>(tree.size());
            ch.next_sibling = id + 1 < first + count ? id + 1 : -1;
            tree.push_back(ch);
          }
          v = tree[v].first_child;
          appendAction(tree[v].object, tree[v].from, tree[v].to);
          apply(s, tree[v].object, tree[v].to);
          tree[v].g = s.g;
          path.push_back(v);
        }
      }
    }
    if (s.away == 0) tree[v].terminal = true;
    // rollout
    while (s.away > 0 && s.depth < max_depth_) {
      // each step costs O(n) and more: poll at every one
      if (ctx.shouldStopNow()) break;
      scratch_.clear();
      for (int k = 0; k < n; ++k)
        if (!s.at_goal[k] && k != s.last && goalFree(s, k)) scratch_.push_back(k);
      if (!scratch_.empty() && uniform01(rng) < 0.8) {
        const int k = scratch_[uniformIndex(rng, scratch_.size())];
        appendAction(k, s.pose[k], in.disk(k).goal);
        apply(s, k, in.disk(k).goal);
        continue;
      }
      // a random object not at goal; clear its goal or take it there
      int k = -1;
      for (int tries = 0; tries < 4 && k < 0; ++tries) {
        const int c = static_cast<int>(uniformIndex(rng, static_cast<std::uint64_t>(n)));
        if (!s.at_goal[c] && c != s.last) k = c;
      }
      if (k < 0) {
        ++s.depth;  // a wasted step still counts toward the depth limit
        continue;
      }
      Vec2 p;
      if (goalFree(s, k)) {
        appendAction(k, s.pose[k], in.disk(k).goal);
        apply(s, k, in.disk(k).goal);
        continue;
      }
      const int j = randomBlocker(s, k, rng);
      if (j >= 0 && samplePose(s, j, k, rng, p)) {
        appendAction(j, s.pose[j], p);
        apply(s, j, p);
      } else {
        ++s.depth;
      }
    }
    if (s.away == 0) {
      ++rollouts_complete;
      ctx.offer(plan);
    }
    // backpropagation
    const double r = reward(s);
    for (std::int32_t u : path) {
      ++tree[u].visits;
      tree[u].value += r;
    }
  }
  ctx.setCounter("tree_nodes", static_cast<double>(tree.size()));
  ctx.setCounter("tree_full", tree_full);
  ctx.setCounter("complete_rollouts", rollouts_complete);
  ctx.setCounter("widened_children", widened_);
  ctx.setCounter("widening_failed", widening_failed_);
  ctx.setCounter("widening_tree_full", widening_full_);
  // the most buffer poses one node offers one object for one goal it clears (1 without widening:
  // an object may still have two buffer children there, each clearing another goal)
  std::size_t most = 0;
  std::vector<std::pair<std::int32_t, std::int32_t>> choices;
  for (const TreeNode& nd : tree) {
    if (nd.num_children == 0) continue;
    choices.clear();
    for (std::int32_t c = nd.first_child; c >= 0; c = tree[c].next_sibling)
      if (tree[c].buffer) choices.emplace_back(tree[c].object, tree[c].clears);
    std::sort(choices.begin(), choices.end());
    for (std::size_t i = 0, j = 0; i < choices.size(); i = j) {
      while (j < choices.size() && choices[j] == choices[i]) ++j;
      most = std::max(most, j - i);
    }
  }
  ctx.setCounter("max_buffer_samples", static_cast<double>(most));
  return SolveStatus::kTimedOut;
}

}  // namespace

std::vector<OptionSpec> mctsOptionSpecs() {
  return {
      {"exploration", OptionType::kDouble, "1.5", "UCB exploration constant"},
      {"discount", OptionType::kDouble, "0.9", "reward discount per depth"},
      {"goal_reward", OptionType::kDouble, "0.7", "reward per object at goal (completion doubles it)"},
      {"max_depth", OptionType::kInt, "0", "rollout depth limit (0: 2n + 2)"},
      {"max_nodes", OptionType::kInt, "500000", "tree-node budget; beyond it leaves are not expanded"},
      {"buffer_attempts", OptionType::kInt, "20", "samples per free-pose draw"},
      {"widening_k", OptionType::kDouble, "1",
       "progressive widening: a node visited N times may hold widening_k * N^widening_alpha "
       "children, the added ones further sampled buffer poses for the objects its buffer children "
       "move; 0: off, one sampled pose per object and node (the paper's MCTS; defaults from the "
       "mcts-widening sweep, docs/results.md)",
       "0"},
      {"widening_alpha", OptionType::kDouble, "0.5", "progressive widening exponent, in (0, 1]"},
      profileOptionSpec(),
  };
}

std::unique_ptr<Planner> makeMctsPlanner(const PlannerOptions& o) {
  MctsOptions opt;
  opt.exploration = o.getDouble("exploration");
  opt.discount = o.getDouble("discount");
  opt.goal_reward = o.getDouble("goal_reward");
  opt.max_depth = o.getInt("max_depth");
  const std::int64_t nodes = o.getInt("max_nodes");
  const std::int64_t attempts = o.getInt("buffer_attempts");
  auto bad = [](const std::string& what) { throw InputError("--option " + what + " for mcts"); };
  if (!(opt.exploration >= 0) || !std::isfinite(opt.exploration)) bad("exploration: must be >= 0");
  if (!(opt.discount > 0 && opt.discount <= 1)) bad("discount: must be in (0, 1]");
  if (!(opt.goal_reward > 0) || !std::isfinite(opt.goal_reward)) bad("goal_reward: must be > 0");
  if (opt.max_depth < 0) bad("max_depth: must be >= 0");
  if (nodes < 2) bad("max_nodes: must be >= 2");
  if (attempts < 1 || attempts > 1000000) bad("buffer_attempts: must be in [1, 1000000]");
  opt.widening_k = o.getDouble("widening_k");
  opt.widening_alpha = o.getDouble("widening_alpha");
  if (!(opt.widening_k >= 0) || !std::isfinite(opt.widening_k)) bad("widening_k: must be >= 0");
  if (!(opt.widening_alpha > 0 && opt.widening_alpha <= 1))
    bad("widening_alpha: must be in (0, 1]");
  opt.max_nodes = static_cast<std::size_t>(nodes);
  opt.buffer_attempts = static_cast<int>(attempts);
  return std::make_unique<MctsPlanner>(opt);
}

}  // namespace rearrange::tabletop
