#include "rearrange/lattice/cycle_following.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "rearrange/lattice/cost.h"

namespace rearrange::lattice {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int rowOf(const Instance& inst, int c) { return (c - 1) / inst.cols(); }
int colOf(const Instance& inst, int c) { return (c - 1) % inst.cols(); }

// Position of w along a -> b (0 at a, 1 at b), used to order children on one carry.
double projection(const Instance& inst, int a, int b, int w) {
  const double br = rowOf(inst, b) - rowOf(inst, a), bc = colOf(inst, b) - colOf(inst, a);
  const double wr = rowOf(inst, w) - rowOf(inst, a), wc = colOf(inst, w) - colOf(inst, a);
  const double len2 = br * br + bc * bc;
  return len2 > 0 ? (wr * br + wc * bc) / len2 : 0.0;
}

int nextIndex(const Cycle& c, int i) { return i + 1 == c.size() ? 0 : i + 1; }

// Cheapest splice of cycle v into a carry of cycle u.
struct Splice {
  double cost = kInf;
  int edge = 0;   // carry of u
  int entry = 0;  // cell index of v
};

// Polls a stop condition once per kPollWork units of work (distance evaluations), so that the
// clock is read about once a millisecond however the work is split: one pair of huge cycles
// (|u| * |v| up to 2.5e11 on a 1000 x 1000 lattice) or millions of tiny ones.
class WorkPoll {
 public:
  explicit WorkPoll(const std::function<bool()>& stop) : stop_(stop) {}
  // True once the condition fired (and from then on).
  bool add(std::int64_t work) {
    work_ += work;
    if (work_ < kPollWork || stopped_) return stopped_;
    work_ = 0;
    stopped_ = stop_ && stop_();
    return stopped_;
  }
  bool stopped() const { return stopped_; }

 private:
  static constexpr std::int64_t kPollWork = std::int64_t{1} << 18;
  const std::function<bool()>& stop_;
  std::int64_t work_ = 0;
  bool stopped_ = false;
};

// When the poll fires the result is meaningless.
Splice bestSplice(const Instance& inst, const Cycle& u, const Cycle& v, WorkPoll& poll) {
  Splice best;
  for (int e = 0; e < u.size(); ++e) {
    if (poll.add(v.size())) return best;
    const int a = u.cells[e], b = u.cells[nextIndex(u, e)];
    const double ab = cellDistance(inst, a, b);
    for (int i = 0; i < v.size(); ++i) {
      const int w = v.cells[i];
      const double c = cellDistance(inst, a, w) + cellDistance(inst, w, b) - ab;
      if (c < best.cost) best = Splice{c, e, i};
    }
  }
  return best;
}

// Nearest cell of a cycle to rest: (2 * distance, index).
Splice rootSplice(const Instance& inst, const Cycle& v) {
  Splice best;
  for (int i = 0; i < v.size(); ++i) {
    const double c = 2 * cellDistance(inst, kRestCell, v.cells[i]);
    if (c < best.cost) best = Splice{c, 0, i};
  }
  return best;
}

// Root cycles in nearest-neighbour order from rest (the arm ends each back at its entry).
// Empty when the poll fires.
std::vector<int> nearestNeighbourOrder(const Instance& inst, const std::vector<Cycle>& cycles,
                                       const SpliceTree& tree, std::vector<int> roots,
                                       WorkPoll& poll) {
  std::vector<int> order;
  int at = kRestCell;
  while (!roots.empty()) {
    if (poll.add(static_cast<std::int64_t>(roots.size()))) return {};
    std::size_t best = 0;
    double best_d = kInf;
    for (std::size_t i = 0; i < roots.size(); ++i) {
      const int r = roots[i];
      const double d = cellDistance(inst, at, cycles[r].cells[tree.nodes[r].entry]);
      if (d < best_d) best_d = d, best = i;
    }
    const int r = roots[best];
    order.push_back(r);
    at = cycles[r].cells[tree.nodes[r].entry];
    roots.erase(roots.begin() + static_cast<long>(best));
  }
  return order;
}

}  // namespace

double spliceCost(const Instance& inst, int a, int w, int b) {
  return cellDistance(inst, a, w) + cellDistance(inst, w, b) - cellDistance(inst, a, b);
}

std::vector<Operation> emitSpliceTree(const Instance& inst, const std::vector<Cycle>& cycles,
                                      const SpliceTree& tree) {
  return *emitSpliceTree(inst, cycles, tree, {});
}

std::optional<std::vector<Operation>> emitSpliceTree(const Instance& inst, const std::vector<Cycle>& cycles,
                                                     const SpliceTree& tree,
                                                     const std::function<bool()>& should_stop) {
  const int n = static_cast<int>(cycles.size());
  if (static_cast<int>(tree.nodes.size()) != n)
    throw std::invalid_argument("emitSpliceTree: one node per cycle expected");
  // children of each cycle, grouped by carry, ordered along it
  std::vector<std::vector<std::vector<int>>> children(n);
  for (int c = 0; c < n; ++c) children[c].resize(cycles[c].size());
  for (int c = 0; c < n; ++c) {
    const SpliceTree::Node& node = tree.nodes[c];
    if (node.entry < 0 || node.entry >= cycles[c].size())
      throw std::invalid_argument("emitSpliceTree: entry out of range");
    if (node.parent == SpliceTree::kRoot) continue;
    if (node.parent < 0 || node.parent >= n || node.parent == c || node.edge < 0 ||
        node.edge >= cycles[node.parent].size())
      throw std::invalid_argument("emitSpliceTree: bad parent or edge");
    children[node.parent][node.edge].push_back(c);
  }
  for (int p = 0; p < n; ++p)
    for (int e = 0; e < cycles[p].size(); ++e) {
      auto& list = children[p][e];
      if (list.size() < 2) continue;
      const int a = cycles[p].cells[e], b = cycles[p].cells[nextIndex(cycles[p], e)];
      std::vector<std::pair<double, int>> keyed;
      for (int c : list) keyed.emplace_back(projection(inst, a, b, cycles[c].cells[tree.nodes[c].entry]), c);
      std::sort(keyed.begin(), keyed.end());
      for (std::size_t i = 0; i < list.size(); ++i) list[i] = keyed[i].second;
    }

  std::vector<Operation> ops;
  ops.reserve(static_cast<std::size_t>(minOperations(cycles)));
  struct Frame {
    int cycle;
    int step;                // carries done so far
    std::size_t next_child;  // next child on the current carry
    int carried_in;          // object held when the cycle was entered (kNoObject from rest)
  };
  std::vector<Frame> stack;
  std::vector<char> emitted(n, 0);
  const auto enter = [&](int c, int carried) {
    if (emitted[c]) throw std::invalid_argument("emitSpliceTree: cycle reached twice");
    emitted[c] = 1;
    const int cell = cycles[c].cells[tree.nodes[c].entry];
    ops.push_back(Operation{cell, inst.startObject(cell), carried});
    stack.push_back(Frame{c, 0, 0, carried});
  };
  for (int r : tree.root_order) {
    if (r < 0 || r >= n || tree.nodes[r].parent != SpliceTree::kRoot)
      throw std::invalid_argument("emitSpliceTree: bad root");
    enter(r, kNoObject);
    while (!stack.empty()) {
      if (should_stop && (ops.size() & 0xFFFF) == 0 && should_stop()) return std::nullopt;
      Frame& f = stack.back();
      const Cycle& cyc = cycles[f.cycle];
      const int L = cyc.size();
      const int j = (tree.nodes[f.cycle].entry + f.step) % L;
      const int from = cyc.cells[j];
      const auto& list = children[f.cycle][j];
      if (f.next_child < list.size()) {
        const int child = list[f.next_child++];
        enter(child, inst.startObject(from));  // invalidates f
        continue;
      }
      const int to = cyc.cells[nextIndex(cyc, j)];
      if (f.step + 1 < L) {
        ops.push_back(Operation{to, inst.startObject(to), inst.startObject(from)});
        ++f.step;
        f.next_child = 0;
      } else {
        // back at the entry: put the last object home, take back what was carried in
        ops.push_back(Operation{to, f.carried_in, inst.startObject(from)});
        stack.pop_back();
      }
    }
  }
  if (std::count(emitted.begin(), emitted.end(), 1) != n)
    throw std::invalid_argument("emitSpliceTree: some cycle is not reachable from the root");
  return ops;
}

SpliceTree sweepTree(const std::vector<Cycle>& cycles) {
  SpliceTree t;
  t.nodes.resize(cycles.size());
  t.root_order.resize(cycles.size());
  std::iota(t.root_order.begin(), t.root_order.end(), 0);
  return t;
}

SpliceTree optimalTree1D(const Instance& inst, const std::vector<Cycle>& cycles) {
  requireOneDimensional(inst, "optimalTree1D");
  struct Carry {
    int lo, hi, cycle, edge;
  };
  std::vector<Carry> carries;
  for (int c = 0; c < static_cast<int>(cycles.size()); ++c)
    for (int e = 0; e < cycles[c].size(); ++e) {
      const int a = cycles[c].cells[e], b = cycles[c].cells[nextIndex(cycles[c], e)];
      carries.push_back(Carry{std::min(a, b), std::max(a, b), c, e});
    }
  std::sort(carries.begin(), carries.end(),
            [](const Carry& x, const Carry& y) { return x.lo < y.lo || (x.lo == y.lo && x.hi > y.hi); });
  SpliceTree t;
  t.nodes.resize(cycles.size());
  // Cycles come sorted by smallest cell x. Among the carries of earlier cycles (lo < x), the
  // one reaching farthest right either crosses x (a free switch) or ends at the previous
  // group's largest cell (a detour of 2 * gap); none: the first cycle, run from rest.
  std::size_t next = 0;
  const Carry* reach = nullptr;
  for (int c = 0; c < static_cast<int>(cycles.size()); ++c) {
    const int x = cycles[c].minCell();
    for (; next < carries.size() && carries[next].lo < x; ++next)
      if (!reach || carries[next].hi > reach->hi) reach = &carries[next];
    if (!reach) {
      t.root_order.push_back(c);
    } else {
      t.nodes[c].parent = reach->cycle;
      t.nodes[c].edge = reach->edge;
    }
  }
  return t;
}

std::optional<SpliceTree> arborescenceTree(const Instance& inst, const std::vector<Cycle>& cycles,
                                           const std::function<bool()>& should_stop) {
  const int n = static_cast<int>(cycles.size());
  WorkPoll poll(should_stop);
  SpliceTree t;
  t.nodes.resize(n);
  std::vector<Splice> from_root(n);
  for (int v = 0; v < n; ++v) {
    if (poll.add(cycles[v].size())) return std::nullopt;
    from_root[v] = rootSplice(inst, cycles[v]);
  }
  std::vector<int> roots;

  if (n <= kMaxArborescenceCycles) {
    // dense graph: node n is the root
    std::vector<std::vector<double>> w(n + 1, std::vector<double>(n + 1, kInf));
    std::vector<std::vector<Splice>> how(n, std::vector<Splice>(n));
    for (int u = 0; u < n; ++u)
      for (int v = 0; v < n; ++v)
        if (u != v) {
          how[u][v] = bestSplice(inst, cycles[u], cycles[v], poll);
          if (poll.add(1)) return std::nullopt;
          w[u][v] = how[u][v].cost;
        }
    for (int v = 0; v < n; ++v) w[n][v] = from_root[v].cost;
    const std::vector<int> parent = minimumArborescence(w, n, should_stop);
    if (parent.empty()) return std::nullopt;
    for (int v = 0; v < n; ++v) {
      if (parent[v] == n) {
        t.nodes[v].entry = from_root[v].entry;
        roots.push_back(v);
      } else {
        const Splice& s = how[parent[v]][v];
        t.nodes[v] = SpliceTree::Node{parent[v], s.edge, s.entry};
      }
    }
  } else {
    // Prim-style: attach the cheapest cycle next, updating candidates from the newcomer only
    std::vector<Splice> best = from_root;
    std::vector<int> best_parent(n, SpliceTree::kRoot);
    std::vector<char> in_tree(n, 0);
    for (int added = 0; added < n; ++added) {
      if (poll.add(n)) return std::nullopt;
      int v = -1;
      for (int x = 0; x < n; ++x)
        if (!in_tree[x] && (v < 0 || best[x].cost < best[v].cost)) v = x;
      in_tree[v] = 1;
      t.nodes[v] = SpliceTree::Node{best_parent[v], best[v].edge, best[v].entry};
      if (best_parent[v] == SpliceTree::kRoot) roots.push_back(v);
      for (int x = 0; x < n; ++x) {
        if (in_tree[x]) continue;
        const Splice s = bestSplice(inst, cycles[v], cycles[x], poll);
        if (poll.add(1)) return std::nullopt;
        if (s.cost < best[x].cost) best[x] = s, best_parent[x] = v;
      }
    }
  }
  t.root_order = nearestNeighbourOrder(inst, cycles, t, roots, poll);
  if (poll.stopped()) return std::nullopt;
  return t;
}

}  // namespace rearrange::lattice
