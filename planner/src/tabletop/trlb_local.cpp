// TRLB's local planner: from one arrangement toward another through the dependency graph, the
// primitive plan and lazy buffer allocation.
#include "rearrange/tabletop/trlb_detail.h"

#include <algorithm>

namespace rearrange::tabletop {

BufferAllocator::Outcome TrlbSolver::Impl::planLocal(const Arrangement& a, const Arrangement& b,
                                                     Rng& rng, const Termination& stop) {
  // dependency graph toward b: g -> s when b[g] overlaps a[s] (the foundation's builder only
  // targets the instance's goal; the predicate is the same)
  graph.objects.clear();
  graph.successors.resize(n);
  for (auto& s : graph.successors) s.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (!samePose(a[i], b[i])) graph.objects.push_back(static_cast<int>(i));
  for (int g : graph.objects)
    for (int s : graph.objects)
      if (s != g && disksCollide(b[g], radii[g], a[s], radii[s])) graph.successors[g].push_back(s);

  local_moves.clear();
  if (!rbm.plan(graph, rng, stop, steps)) {
    reached.assign(a.begin(), a.end());
    return BufferAllocator::Outcome::kStopped;
  }
  dfs_states += rbm.statesCreated();
  running_buffer = std::max(running_buffer, rbm.runningBuffer());
  return allocator.execute(instance.table(), radii, a, b, steps, buffer_params, rng, stop,
                           local_moves, reached);
}

}  // namespace rearrange::tabletop
