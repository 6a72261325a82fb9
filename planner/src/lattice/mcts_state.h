#pragma once
// The state MCTS-MBLR searches over (Gao and Yu, Sec. V-C): the arrangement, the held objects
// and the arm cell, with the paper's action reductions:
//   - operate only at cells whose goal object is not in place;
//   - at a cell whose goal object is held, place it (swapping out what is there);
//   - 1D: the next cell lies between the nearest goal cells of held objects left and right of
//     the arm (the lattice ends when there is none on a side).
// Ours, to keep the tree finite and small: an empty cell only ever receives its goal object;
// a wrong placement (a swap that leaves a wrong object) only when all k buffers are full.
#include <vector>

#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"

namespace rearrange::lattice {

class MctsState {
 public:
  explicit MctsState(const Instance& inst);

  bool solved() const { return misplaced_ == 0 && held_.empty(); }
  int arm() const { return arm_; }
  const std::vector<int>& held() const { return held_; }
  int content(int cell) const { return content_[cell]; }

  // The reduced action set, in a fixed order (cells ascending, then held objects ascending).
  void actions(std::vector<Operation>& out) const;
  // Actions that put an object home or lift one into a free buffer: what the rollout policy
  // uses; from any state they reach the goal within 2 m operations.
  void productiveActions(std::vector<Operation>& out) const;
  // Applies a legal operation; returns the travel to its cell.
  double apply(const Operation& op);

 private:
  void candidates(std::vector<Operation>& out, bool productive_only) const;

  const Instance* inst_;
  std::vector<int> content_;  // per cell (1-based), kNoObject when empty
  std::vector<int> held_;     // sorted
  int arm_;
  int misplaced_;             // cells whose content is not their goal object
};

}  // namespace rearrange::lattice
