// TRLB's high level: two search trees of arrangements, grown toward each other's roots by the
// local planner until they meet.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "tabletop/trlb_detail.h"
#include "tabletop/trlb_infeasible.h"

namespace rearrange::tabletop {
namespace {

std::vector<std::unique_ptr<TrlbScratch>>& scratchPool() {
  thread_local std::vector<std::unique_ptr<TrlbScratch>> pool;
  return pool;
}

}  // namespace

const char* trlbStatusName(TrlbStatus status) {
  switch (status) {
    case TrlbStatus::kSolved:
      return "solved";
    case TrlbStatus::kTimedOut:
      return "timed_out";
    case TrlbStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

std::unique_ptr<TrlbScratch> TrlbScratch::acquire() {
  auto& pool = scratchPool();
  if (pool.empty()) return std::make_unique<TrlbScratch>();
  std::unique_ptr<TrlbScratch> s = std::move(pool.back());
  pool.pop_back();
  return s;
}

void TrlbScratch::release(std::unique_ptr<TrlbScratch> scratch) {
  // a few per thread (solvers nest rarely), and none that a huge instance or search left large
  // (per-object lists grow with n^2 on thousands of objects; trees with n times their nodes)
  auto& pool = scratchPool();
  const std::size_t tree_bytes =
      sizeof(Vec2) * scratch->node_poses.capacity() + sizeof(Move) * scratch->node_moves.capacity();
  if (pool.size() < 4 && scratch->objects <= 1024 && tree_bytes <= (std::size_t{8} << 20) &&
      scratch->rbm.footprintBytes() <= (std::size_t{8} << 20))
    pool.push_back(std::move(scratch));
}

TrlbSolver::Impl::Impl(const Instance& inst, TrlbOptions opts)
    : scratch(TrlbScratch::acquire()),
      instance(inst),
      options(opts),
      n(inst.size()),
      goal(inst.goalArrangement()),
      graph(scratch->graph),
      rbm(scratch->rbm),
      allocator(scratch->allocator),
      steps(scratch->steps),
      local_moves(scratch->local_moves),
      reached(scratch->reached),
      node_poses(scratch->node_poses),
      node_parent(scratch->node_parent),
      node_side(scratch->node_side),
      move_begin(scratch->move_begin),
      move_end(scratch->move_end),
      node_moves(scratch->node_moves),
      tree(scratch->tree),
      from_scratch(scratch->from_scratch),
      to_scratch(scratch->to_scratch),
      plan_moves(scratch->plan_moves),
      chain(scratch->chain) {
  scratch->objects = std::max(scratch->objects, n);
  radii.reserve(n);
  for (std::size_t i = 0; i < n; ++i) radii.push_back(inst.radius(i));
  rbm.setStateBudget(options.dfs_states_per_limit);
  rbm.setRetries(std::max(0, options.dfs_retries));
  buffer_params.samples_per_buffer = std::max(1, options.buffer_samples);
  buffer_params.rounds = std::max(1, options.buffer_rounds);
  const double side = std::max(inst.table().width, inst.table().height);
  const double tol = options.node_tolerance * side;
  node_tolerance_sq = tol * tol;
}

TrlbSolver::Impl::~Impl() { TrlbScratch::release(std::move(scratch)); }

int TrlbSolver::Impl::addNode(int side, const Arrangement& arrangement, int parent,
                              const std::vector<Move>& moves) {
  const int id = static_cast<int>(node_parent.size());
  node_poses.insert(node_poses.end(), arrangement.begin(), arrangement.end());
  node_parent.push_back(parent);
  node_side.push_back(side);
  move_begin.push_back(static_cast<int>(node_moves.size()));
  node_moves.insert(node_moves.end(), moves.begin(), moves.end());
  move_end.push_back(static_cast<int>(node_moves.size()));
  tree[side].push_back(id);
  return id;
}

void TrlbSolver::Impl::loadPoses(int node, Arrangement& out) const {
  out.assign(poses(node), poses(node) + n);
}

bool TrlbSolver::Impl::isNew(int side, const Arrangement& arrangement) const {
  for (int node : tree[side]) {
    const Vec2* p = poses(node);
    double d2 = 0;
    std::size_t i = 0;
    for (; i < n && d2 < node_tolerance_sq; ++i) d2 += (p[i] - arrangement[i]).squaredNorm();
    if (d2 < node_tolerance_sq) return false;
  }
  return true;
}

int TrlbSolver::Impl::findEqual(int side, const Arrangement& arrangement) const {
  for (int node : tree[side]) {
    const Vec2* p = poses(node);
    std::size_t i = 0;
    while (i < n && samePose(p[i], arrangement[i])) ++i;
    if (i == n) return node;
  }
  return -1;
}

int TrlbSolver::Impl::nearest(int side, int node) const {
  const Vec2* q = poses(node);
  int best = tree[side].front(), best_same = -1;
  for (int other : tree[side]) {
    const Vec2* p = poses(other);
    int same = 0;
    for (std::size_t i = 0; i < n; ++i) same += samePose(p[i], q[i]) ? 1 : 0;
    if (same > best_same) {
      best_same = same;
      best = other;
    }
  }
  return best;
}

void TrlbSolver::Impl::buildPlan(int left, int right, std::vector<Move>& out) const {
  out.clear();
  // start tree: root -> left
  chain.clear();
  for (int k = left; k >= 0; k = node_parent[k]) chain.push_back(k);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it)
    out.insert(out.end(), node_moves.begin() + move_begin[*it], node_moves.begin() + move_end[*it]);
  // goal tree: right -> root, each move undone
  for (int k = right; k >= 0; k = node_parent[k])
    for (int m = move_end[k] - 1; m >= move_begin[k]; --m)
      out.push_back({node_moves[m].object, node_moves[m].to, node_moves[m].from});
}

TrlbSolver::TrlbSolver(const Instance& instance, TrlbOptions options)
    : impl_(std::make_unique<Impl>(instance, options)) {}
TrlbSolver::~TrlbSolver() = default;

const Instance& TrlbSolver::instance() const { return impl_->instance; }
const TrlbOptions& TrlbSolver::options() const { return impl_->options; }

TrlbStatus TrlbSolver::solve(const Termination& budget, Rng& rng, TrlbResult& out,
                             std::uint64_t iterations_before) {
  return solve(impl_->instance.startArrangement(), impl_->instance.robot().start, budget, rng, out,
               iterations_before);
}

TrlbStatus TrlbSolver::solve(const Arrangement& current, const Vec2& robot,
                             const Termination& budget, Rng& rng, TrlbResult& out,
                             std::uint64_t iterations_before) {
  Impl& s = *impl_;
  if (current.size() != s.n)
    throw std::invalid_argument("TrlbSolver::solve: arrangement has " +
                                std::to_string(current.size()) + " objects, the instance " +
                                std::to_string(s.n));
  out.actions.clear();
  out.cost = PlanCost{};
  out.iterations = 0;
  out.tree_nodes = 0;
  out.message.clear();
  s.running_buffer = 0;
  s.dfs_states = 0;
  s.pair_tests = 0;
  s.search_children = 0;
  const std::uint64_t failures_before = s.allocator.failures();
  const std::uint64_t buffer_tests_before = s.allocator.diskTests();
  auto finish = [&](TrlbStatus status) {
    out.status = status;
    out.tree_nodes = s.node_parent.size();
    out.buffer_failures = s.allocator.failures() - failures_before;
    out.dfs_states = s.dfs_states;
    out.pair_tests = s.pair_tests;
    out.search_children = s.search_children;
    out.buffer_tests = s.allocator.diskTests() - buffer_tests_before;
    out.running_buffer = s.running_buffer;
    return status;
  };

  std::size_t away = 0;
  for (std::size_t i = 0; i < s.n; ++i) away += samePose(current[i], s.goal[i]) ? 0 : 1;
  if (away == 0) return finish(TrlbStatus::kSolved);

  s.node_poses.clear();
  s.node_parent.clear();
  s.node_side.clear();
  s.move_begin.clear();
  s.move_end.clear();
  s.node_moves.clear();
  s.tree[0].clear();
  s.tree[1].clear();
  s.local_moves.clear();
  const int roots[2] = {s.addNode(0, current, -1, s.local_moves),
                        s.addNode(1, s.goal, -1, s.local_moves)};

  auto stopNow = [&] { return budget.shouldStop(iterations_before + out.iterations); };
  // One extension of tree `side` from `from` toward node `to` of the other tree. Returns the
  // new node (-1: none), and sets bridge (start-tree node, goal-tree node) when they meet.
  std::pair<int, int> bridge{-1, -1};
  bool stopped = false, stalled = false, proof_tried = false;
  auto grow = [&](int side, int from, int to) -> int {
    ++out.iterations;
    s.loadPoses(from, s.from_scratch);
    s.loadPoses(to, s.to_scratch);
    const BufferAllocator::Outcome outcome = s.planLocal(s.from_scratch, s.to_scratch, rng, budget);
    if (outcome == BufferAllocator::Outcome::kStopped) {
      stopped = true;
      return -1;
    }
    if (outcome == BufferAllocator::Outcome::kComplete) {
      const int node = s.addNode(side, s.reached, from, s.local_moves);
      bridge = side == 0 ? std::make_pair(node, to) : std::make_pair(to, node);
      return node;
    }
    if (!s.isNew(side, s.reached)) {
      stalled = true;
      return -1;
    }
    const int node = s.addNode(side, s.reached, from, s.local_moves);
    const int equal = s.findEqual(1 - side, s.reached);
    if (equal >= 0) bridge = side == 0 ? std::make_pair(node, equal) : std::make_pair(equal, node);
    return node;
  };

  while (bridge.first < 0) {
    for (int side = 0; side < 2 && bridge.first < 0; ++side) {
      if (stopNow()) return finish(TrlbStatus::kTimedOut);
      const std::vector<int>& nodes = s.tree[side];
      const int from = nodes[uniformIndex(rng, nodes.size())];
      const int node = grow(side, from, roots[1 - side]);
      if (stopped) return finish(TrlbStatus::kTimedOut);
      if (stalled && !proof_tried) {
        // the first extension that found no new arrangement: perhaps there is no room at all
        proof_tried = true;
        const DependencyGraph graph = buildDependencyGraph(s.instance, current);
        out.message = proveInfeasible(s.instance, current, stronglyConnectedComponents(graph));
        if (!out.message.empty()) return finish(TrlbStatus::kInfeasible);
      }
      if (node < 0 || bridge.first >= 0) continue;
      // a new node: let the other tree reach for it from its nearest node
      if (stopNow()) return finish(TrlbStatus::kTimedOut);
      grow(1 - side, s.nearest(1 - side, node), node);
      if (stopped) return finish(TrlbStatus::kTimedOut);
    }
  }

  s.buildPlan(bridge.first, bridge.second, s.plan_moves);
  out.actions.reserve(s.plan_moves.size());
  for (const Move& m : s.plan_moves)
    out.actions.push_back(Action{s.instance.disk(m.object).id, m.from, m.to});
  if (s.options.post_process) {
    postProcessActions(out.actions);
    // the merge may be stopped midway: each step keeps the plan valid, so it is kept as is
    if (s.options.merge_repeated && mergeRepeatedMoves(s.instance, current, robot, out.actions, budget))
      postProcessActions(out.actions);
  }
  out.cost = actionsCost(s.instance, robot, out.actions);
  return finish(TrlbStatus::kSolved);
}

}  // namespace rearrange::tabletop
