#include "rearrange/tabletop/dependency_graph.h"

#include <algorithm>
#include <cmath>
#include <functional>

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
  g.successors.resize(n);
  for (auto& succ : g.successors) succ.clear();
  for (int i = 0; i < n; ++i)
    if (!samePose(from[i], to[i])) g.objects.push_back(i);
  const auto edge = [&](int gi, int s) {
    return s != gi && disksCollide(to[gi], radii[gi], from[s], radii[s]);
  };
  if (g.objects.size() < kGridFrom) {
    for (int gi : g.objects)
      for (int s : g.objects)
        if (edge(gi, s)) g.successors[gi].push_back(s);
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

std::vector<std::vector<int>> stronglyConnectedComponents(const DependencyGraph& graph) {
  // Tarjan's algorithm, iterative; it emits components sinks first, which is solving order
  const int n = static_cast<int>(graph.successors.size());
  std::vector<int> index(n, -1), low(n, 0), stack;
  std::vector<char> on_stack(n, 0);
  std::vector<std::vector<int>> out;
  int counter = 0;
  struct Frame {
    int v;
    std::size_t next;
  };
  std::vector<Frame> frames;
  for (int root : graph.objects) {
    if (index[root] >= 0) continue;
    frames.push_back({root, 0});
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = 1;
    while (!frames.empty()) {
      Frame& f = frames.back();
      const auto& succ = graph.successors[f.v];
      if (f.next < succ.size()) {
        const int w = succ[f.next++];
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          frames.push_back({w, 0});
        } else if (on_stack[w]) {
          low[f.v] = std::min(low[f.v], index[w]);
        }
        continue;
      }
      const int v = f.v;
      frames.pop_back();
      if (!frames.empty()) low[frames.back().v] = std::min(low[frames.back().v], low[v]);
      if (low[v] == index[v]) {
        std::vector<int> comp;
        int w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          comp.push_back(w);
        } while (w != v);
        std::sort(comp.begin(), comp.end());
        out.push_back(std::move(comp));
      }
    }
  }
  return out;
}

}  // namespace rearrange::tabletop
