#include "rearrange/tabletop/dependency_graph.h"

#include <algorithm>
#include <functional>

namespace rearrange::tabletop {

bool DependencyGraph::dependsOn(int g, int s) const {
  const auto& succ = successors[g];
  return std::find(succ.begin(), succ.end(), s) != succ.end();
}

DependencyGraph buildDependencyGraph(const Instance& instance, const Arrangement& current) {
  DependencyGraph g;
  const int n = static_cast<int>(instance.size());
  g.successors.assign(n, {});
  std::vector<char> away(n, 0);
  for (int i = 0; i < n; ++i)
    if (!samePose(current[i], instance.disk(i).goal)) {
      away[i] = 1;
      g.objects.push_back(i);
    }
  for (int gi : g.objects)
    for (int s : g.objects)
      if (s != gi && disksCollide(instance.disk(gi).goal, instance.radius(gi), current[s], instance.radius(s)))
        g.successors[gi].push_back(s);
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
