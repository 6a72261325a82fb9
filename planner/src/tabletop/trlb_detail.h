#pragma once
// Internals of TrlbSolver shared by its source files (trlb_local.cpp: the local planner,
// trlb_tree.cpp: the bidirectional trees). Not part of the interface.
#include <memory>
#include <vector>

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/dependency_graph.h"
#include "rearrange/tabletop/trlb.h"
#include "tabletop/trlb_buffers.h"
#include "tabletop/trlb_primitive.h"

namespace rearrange::tabletop {

// The memory a run works in, none of it carried from one run to the next: each is cleared or
// refilled before it is read. A solver takes one from a per-thread pool and gives it back, so
// a fresh solver per instance (what the registered planners make) allocates nothing once its
// thread has solved an instance as large.
struct TrlbScratch {
  DependencyGraph graph;
  RunningBufferPlanner rbm;
  BufferAllocator allocator;
  std::vector<PrimitiveStep> steps;
  std::vector<Move> local_moves;
  Arrangement reached;
  std::vector<Vec2> node_poses;
  std::vector<int> node_parent, node_side, move_begin, move_end;
  std::vector<Move> node_moves;
  std::vector<int> tree[2];
  Arrangement from_scratch, to_scratch;
  std::vector<Move> plan_moves;
  std::vector<int> chain;
  std::size_t objects = 0;  // of the largest instance it served

  static std::unique_ptr<TrlbScratch> acquire();
  static void release(std::unique_ptr<TrlbScratch> scratch);
};

struct TrlbSolver::Impl {
  Impl(const Instance& inst, TrlbOptions opts);
  ~Impl();
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  std::unique_ptr<TrlbScratch> scratch;  // the members below that are references live here

  const Instance& instance;
  TrlbOptions options;
  std::size_t n;
  std::vector<double> radii;
  Arrangement goal;
  BufferParams buffer_params;
  double node_tolerance_sq;  // squared, in instance units

  // local planner: from A toward B; moves and the arrangement reached land in local_moves and
  // reached.
  BufferAllocator::Outcome planLocal(const Arrangement& a, const Arrangement& b, Rng& rng,
                                     const Termination& stop);
  DependencyGraph& graph;
  RunningBufferPlanner& rbm;
  BufferAllocator& allocator;
  std::vector<PrimitiveStep>& steps;
  std::vector<Move>& local_moves;
  Arrangement& reached;
  int running_buffer = 0;
  std::uint64_t dfs_states = 0;
  std::uint64_t pair_tests = 0, search_children = 0;  // work counters of this run

  // search trees: side 0 grows from the start, side 1 from the goal; node k's arrangement is
  // node_poses[k*n, (k+1)*n), its moves from the parent node_moves[move_begin[k], move_end[k])
  int addNode(int side, const Arrangement& arrangement, int parent, const std::vector<Move>& moves);
  const Vec2* poses(int node) const { return &node_poses[static_cast<std::size_t>(node) * n]; }
  void loadPoses(int node, Arrangement& out) const;
  bool isNew(int side, const Arrangement& arrangement) const;
  int findEqual(int side, const Arrangement& arrangement) const;  // -1 when none
  int nearest(int side, int node) const;                          // most objects at the same pose
  void buildPlan(int left, int right, std::vector<Move>& out) const;
  std::vector<Vec2>& node_poses;
  std::vector<int>&node_parent, &node_side, &move_begin, &move_end;
  std::vector<Move>& node_moves;
  std::vector<int> (&tree)[2];

  Arrangement &from_scratch, &to_scratch;
  std::vector<Move>& plan_moves;
  std::vector<int>& chain;  // buildPlan's
};

}  // namespace rearrange::tabletop
