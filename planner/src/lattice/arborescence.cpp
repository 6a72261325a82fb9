// Minimum spanning arborescence, Chu-Liu/Edmonds, written out with the contraction and the
// expansion so the chosen edges come back (not only the total weight).
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rearrange/lattice/cycle_following.h"

namespace rearrange::lattice {
namespace {

struct Edge {
  int u, v;
  double w;
};

// Stopped midway: unwinds the contraction levels.
struct Stopped {};

void poll(const std::function<bool()>& stop) {
  if (stop && stop()) throw Stopped{};
}

// Index into `edges` of the in-edge chosen for each node (-1 for the root).
std::vector<int> solveLevel(int n, int root, const std::vector<Edge>& edges,
                            const std::function<bool()>& stop) {
  poll(stop);
  // cheapest in-edge of every node
  std::vector<int> in(n, -1);
  for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
    if ((i & 4095) == 4095) poll(stop);
    const Edge& e = edges[i];
    if (e.u == e.v || e.v == root) continue;
    if (in[e.v] < 0 || e.w < edges[in[e.v]].w) in[e.v] = i;
  }
  for (int v = 0; v < n; ++v)
    if (v != root && in[v] < 0) throw std::invalid_argument("minimumArborescence: a node is unreachable");

  // cycles among the chosen in-edges
  std::vector<int> comp(n, -1), mark(n, -1);
  int comps = 0;
  bool has_cycle = false;
  for (int s = 0; s < n; ++s) {
    int v = s;
    while (v != root && mark[v] < 0 && comp[v] < 0) {
      mark[v] = s;
      v = edges[in[v]].u;
    }
    if (v != root && mark[v] == s && comp[v] < 0) {
      has_cycle = true;
      for (int x = v;; x = edges[in[x]].u) {
        comp[x] = comps;
        if (edges[in[x]].u == v) break;
      }
      ++comps;
    }
  }
  if (!has_cycle) return in;
  for (int v = 0; v < n; ++v)
    if (comp[v] < 0) comp[v] = comps++;

  // contract: an edge into a cycle node pays for dropping that node's cycle in-edge
  std::vector<Edge> contracted;
  std::vector<int> origin;
  for (int i = 0; i < static_cast<int>(edges.size()); ++i) {
    if ((i & 4095) == 4095) poll(stop);
    const Edge& e = edges[i];
    const int cu = comp[e.u], cv = comp[e.v];
    if (cu == cv || e.v == root) continue;
    contracted.push_back(Edge{cu, cv, e.w - edges[in[e.v]].w});
    origin.push_back(i);
  }
  const std::vector<int> sub = solveLevel(comps, comp[root], contracted, stop);

  // expand: each component's chosen edge replaces its target's cycle in-edge
  std::vector<int> out = in;
  out[root] = -1;
  for (int c = 0; c < comps; ++c) {
    if (c == comp[root]) continue;
    const int i = origin[sub[c]];
    out[edges[i].v] = i;
  }
  return out;
}

}  // namespace

std::vector<int> minimumArborescence(const std::vector<std::vector<double>>& weight, int root,
                                     const std::function<bool()>& should_stop) {
  const int n = static_cast<int>(weight.size());
  if (root < 0 || root >= n) throw std::invalid_argument("minimumArborescence: bad root");
  std::vector<Edge> edges;
  for (int u = 0; u < n; ++u) {
    if (static_cast<int>(weight[u].size()) != n)
      throw std::invalid_argument("minimumArborescence: weight matrix must be square");
    for (int v = 0; v < n; ++v)
      if (u != v && v != root && std::isfinite(weight[u][v])) edges.push_back(Edge{u, v, weight[u][v]});
  }
  std::vector<int> in;
  try {
    in = solveLevel(n, root, edges, should_stop);
  } catch (const Stopped&) {
    return {};
  }
  std::vector<int> parent(n, -1);
  for (int v = 0; v < n; ++v)
    if (v != root) parent[v] = edges[in[v]].u;
  return parent;
}

}  // namespace rearrange::lattice
