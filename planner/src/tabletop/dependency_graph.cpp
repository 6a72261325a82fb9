#include "rearrange/tabletop/dependency_graph.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace rearrange::tabletop {

bool DependencyGraph::dependsOn(int g, int s) const {
  const auto& succ = successors[g];
  return std::find(succ.begin(), succ.end(), s) != succ.end();
}

namespace {

// Below this many objects away from their goal the all-pairs test is as fast as binning.
constexpr std::size_t kGridFrom = 256;

// The current centres of `objects` binned in a uniform grid (counting sort, no per-cell
// vectors). Cells are at least 2 * r_max wide, so every disk that can touch a disk centred in
// a cell lies in the 3 x 3 block around it; there are about as many cells as objects, since
// the dependency graph is rebuilt at every TRLB extension.
class CentreGrid {
 public:
  CentreGrid(const std::vector<double>& radii, const Arrangement& current, const std::vector<int>& objects) {
    double r_max = 0, lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;
    bool first = true;
    for (int s : objects) {
      r_max = std::max(r_max, radii[s]);
      const Vec2& p = current[s];
      lo_x = first ? p.x() : std::min(lo_x, p.x());
      hi_x = first ? p.x() : std::max(hi_x, p.x());
      lo_y = first ? p.y() : std::min(lo_y, p.y());
      hi_y = first ? p.y() : std::max(hi_y, p.y());
      first = false;
    }
    lo_x_ = lo_x;
    lo_y_ = lo_y;
    const double area = std::max(hi_x - lo_x, 1e-12) * std::max(hi_y - lo_y, 1e-12);
    cell_ = std::max(2 * r_max, std::sqrt(area / static_cast<double>(objects.size())));
    nx_ = std::clamp(static_cast<int>((hi_x - lo_x) / cell_) + 1, 1, 4096);
    ny_ = std::clamp(static_cast<int>((hi_y - lo_y) / cell_) + 1, 1, 4096);
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (int s : objects) ++start_[cellOf(current[s]) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(objects.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (int s : objects) items_[fill[cellOf(current[s])]++] = s;
  }

  // Appends the objects binned in the 3 x 3 block around p.
  void near(const Vec2& p, std::vector<int>& out) const {
    const int cx = ix(p.x()), cy = iy(p.y());
    for (int y = std::max(0, cy - 1); y <= std::min(ny_ - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(nx_ - 1, cx + 1); ++x) {
        const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
        out.insert(out.end(), items_.begin() + start_[c], items_.begin() + start_[c + 1]);
      }
  }

 private:
  int ix(double x) const { return std::clamp(static_cast<int>(std::floor((x - lo_x_) / cell_)), 0, nx_ - 1); }
  int iy(double y) const { return std::clamp(static_cast<int>(std::floor((y - lo_y_) / cell_)), 0, ny_ - 1); }
  std::size_t cellOf(const Vec2& p) const { return static_cast<std::size_t>(iy(p.y())) * nx_ + ix(p.x()); }
  double lo_x_ = 0, lo_y_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_, items_;
};

}  // namespace

void buildDependencyGraph(const std::vector<double>& radii, const Arrangement& from,
                          const Arrangement& to, DependencyGraph& g) {
  const int n = static_cast<int>(radii.size());
  g.objects.clear();
  g.pair_tests = 0;
  g.successors.resize(n);
  for (auto& succ : g.successors) succ.clear();
  for (int i = 0; i < n; ++i)
    if (!samePose(from[i], to[i])) g.objects.push_back(i);
  const auto edge = [&](int gi, int s) {
    ++g.pair_tests;
    return s != gi && disksCollide(to[gi], radii[gi], from[s], radii[s]);
  };
  if (g.objects.size() < kGridFrom) {
    // sweep: the starts sorted by x, so each goal meets only the starts within r_g + r_max of
    // it in x (a fifth of the pairs on the TRLB disk suite) instead of all of them
    thread_local std::vector<std::pair<double, int>> by_x;
    by_x.clear();
    double r_max = 0;
    for (int s : g.objects) {
      by_x.push_back({from[s].x(), s});
      r_max = std::max(r_max, radii[s]);
    }
    std::sort(by_x.begin(), by_x.end());
    for (int gi : g.objects) {
      // a disk of s can touch g's goal only when |dx| < r_g + r_s; the margin is for rounding
      const double half = (radii[gi] + r_max) * (1 + 1e-12) + 1e-12, x = to[gi].x();
      auto it = std::lower_bound(by_x.begin(), by_x.end(), std::make_pair(x - half, -1));
      std::vector<int>& succ = g.successors[gi];
      for (; it != by_x.end() && it->first <= x + half; ++it)
        if (edge(gi, it->second)) {
          // a fresh graph: room for the usual few edges at once, not three growths
          if (succ.capacity() == 0) succ.reserve(8);
          succ.push_back(it->second);
        }
      std::sort(succ.begin(), succ.end());  // in index order, as the all-pairs test gave them
    }
    return;
  }
  // thousands of objects: the all-pairs test would be O(n^2) at every TRLB extension
  const CentreGrid grid(radii, from, g.objects);
  std::vector<int> near;
  for (int gi : g.objects) {
    near.clear();
    grid.near(to[gi], near);
    std::sort(near.begin(), near.end());  // successors in index order, as the all-pairs test
    for (int s : near)
      if (edge(gi, s)) g.successors[gi].push_back(s);
  }
}

DependencyGraph buildDependencyGraph(const Instance& instance, const Arrangement& current) {
  std::vector<double> radii(instance.size());
  for (std::size_t i = 0; i < radii.size(); ++i) radii[i] = instance.radius(i);
  DependencyGraph g;
  buildDependencyGraph(radii, current, instance.goalArrangement(), g);
  return g;
}

void stronglyConnectedComponents(const DependencyGraph& graph, SccWorkspace& ws) {
  // Tarjan's algorithm, iterative; it emits components sinks first, which is solving order
  const int n = static_cast<int>(graph.successors.size());
  ws.index.assign(n, -1);
  ws.low.assign(n, 0);
  ws.on_stack.assign(n, 0);
  ws.stack.clear();
  ws.frames.clear();
  ws.vertices.clear();
  ws.begin.assign(1, 0);
  std::vector<int>& index = ws.index;
  std::vector<int>& low = ws.low;
  std::vector<int>& stack = ws.stack;
  int counter = 0;
  for (int root : graph.objects) {
    if (index[root] >= 0) continue;
    ws.frames.push_back({root, 0});
    index[root] = low[root] = counter++;
    stack.push_back(root);
    ws.on_stack[root] = 1;
    while (!ws.frames.empty()) {
      auto& [v_top, next] = ws.frames.back();
      const auto& succ = graph.successors[v_top];
      if (next < succ.size()) {
        const int from = v_top;
        const int w = succ[next++];
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          ws.on_stack[w] = 1;
          ws.frames.push_back({w, 0});
        } else if (ws.on_stack[w]) {
          low[from] = std::min(low[from], index[w]);
        }
        continue;
      }
      const int v = v_top;
      ws.frames.pop_back();
      if (!ws.frames.empty()) low[ws.frames.back().first] = std::min(low[ws.frames.back().first], low[v]);
      if (low[v] == index[v]) {
        const std::size_t first = ws.vertices.size();
        int w;
        do {
          w = stack.back();
          stack.pop_back();
          ws.on_stack[w] = 0;
          ws.vertices.push_back(w);
        } while (w != v);
        std::sort(ws.vertices.begin() + static_cast<long>(first), ws.vertices.end());
        ws.begin.push_back(static_cast<int>(ws.vertices.size()));
      }
    }
  }
}

std::vector<std::vector<int>> stronglyConnectedComponents(const DependencyGraph& graph) {
  SccWorkspace ws;
  stronglyConnectedComponents(graph, ws);
  std::vector<std::vector<int>> out(ws.components());
  for (std::size_t c = 0; c < out.size(); ++c)
    out[c].assign(ws.vertices.begin() + ws.begin[c], ws.vertices.begin() + ws.begin[c + 1]);
  return out;
}

}  // namespace rearrange::tabletop
