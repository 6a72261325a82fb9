// TRLB's local planner: from one arrangement toward another through the dependency graph, the
// primitive plan and lazy buffer allocation.
#include "tabletop/trlb_detail.h"

#include <algorithm>

namespace rearrange::tabletop {

BufferAllocator::Outcome TrlbSolver::Impl::planLocal(const Arrangement& a, const Arrangement& b,
                                                     Rng& rng, const Termination& stop) {
  // dependency graph toward b: g -> s when b[g] overlaps a[s] (the predicate of the
  // foundation's builder, toward any arrangement)
  buildDependencyGraph(radii, a, b, graph);
  pair_tests += graph.pair_tests;

  local_moves.clear();
  if (!rbm.plan(graph, rng, stop, steps)) {
    reached.assign(a.begin(), a.end());
    return BufferAllocator::Outcome::kStopped;
  }
  dfs_states += rbm.statesCreated();
  search_children += rbm.childrenWeighed();
  running_buffer = std::max(running_buffer, rbm.runningBuffer());
  return allocator.execute(instance.table(), radii, a, b, steps, buffer_params, rng, stop,
                           local_moves, reached);
}

}  // namespace rearrange::tabletop
