#pragma once
// The dependency graph of TRLB/ORLA*: over the objects not at their goal, an edge g -> s when
// the goal of g overlaps the start of s (s must leave before g can be placed). Radii may
// differ: the test is disksCollide(goal_g, r_g, start_s, r_s).
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "rearrange/tabletop/instance.h"

namespace rearrange::tabletop {

struct DependencyGraph {
  // Object indices that are not at their goal, in index order; graph vertices are these.
  std::vector<int> objects;
  // successors[i]: object indices s with an edge objects-index i -> s; indexed by object index
  // (empty for objects at goal).
  std::vector<std::vector<int>> successors;

  bool dependsOn(int g, int s) const;

  // Disk pairs the last build tested (a work counter; the edges do not depend on it).
  std::uint64_t pair_tests = 0;
};

// From an arbitrary current arrangement (object index -> centre) toward the goal.
DependencyGraph buildDependencyGraph(const Instance& instance, const Arrangement& current);
// From arrangement `from` toward `to` (radii by object index), into `out` (its memory reused).
// Past a few hundred objects the disks are binned in a grid: O(n) for the scenes we generate,
// where the all-pairs test took seconds on 20000 objects. Same edges, same order either way.
void buildDependencyGraph(const std::vector<double>& radii, const Arrangement& from,
                          const Arrangement& to, DependencyGraph& out);
inline DependencyGraph buildDependencyGraph(const Instance& instance) {
  return buildDependencyGraph(instance, instance.startArrangement());
}

// Strongly connected components (Tarjan) in the order they are to be solved: when g -> s and
// the two lie in different components, s's component comes first (s must leave before g is
// placed). Each component lists object indices.
std::vector<std::vector<int>> stronglyConnectedComponents(const DependencyGraph& graph);

// The same components, flat, into memory the caller keeps (a planner that asks at every step
// allocates nothing once warmed up): component c is vertices[begin[c], begin[c + 1]).
struct SccWorkspace {
  std::vector<int> begin, vertices;
  std::size_t components() const { return begin.empty() ? 0 : begin.size() - 1; }
  // Tarjan's scratch
  std::vector<int> index, low, stack;
  std::vector<char> on_stack;
  std::vector<std::pair<int, std::size_t>> frames;  // (vertex, next successor)
};
void stronglyConnectedComponents(const DependencyGraph& graph, SccWorkspace& out);

}  // namespace rearrange::tabletop
