#include "lattice/mcts_state.h"

#include <algorithm>

#include "rearrange/lattice/cost.h"

namespace rearrange::lattice {

MctsState::MctsState(const Instance& inst)
    : inst_(&inst), content_(inst.cells() + 1, kNoObject), arm_(kRestCell), misplaced_(0) {
  for (int c = 1; c <= inst.cells(); ++c) {
    content_[c] = inst.startObject(c);
    misplaced_ += content_[c] != inst.goalObject(c);
  }
}

void MctsState::candidates(std::vector<Operation>& out, bool productive_only) const {
  out.clear();
  const Instance& inst = *inst_;
  const int m = inst.cells();
  const int k = inst.buffers();
  const bool full = static_cast<int>(held_.size()) >= k;
  int lo = 1, hi = m;
  if (inst.isOneDimensional() && !held_.empty()) {
    // between the nearest goal cells of held objects on either side of the arm
    for (int o : held_) {
      const int g = inst.goalCell(o);
      if (g < arm_) lo = std::max(lo, g);
      if (g > arm_) hi = std::min(hi, g);
    }
  }
  for (int c = lo; c <= hi; ++c) {
    const int goal = inst.goalObject(c);
    const int here = content_[c];
    if (here == goal) continue;
    if (std::binary_search(held_.begin(), held_.end(), goal)) {
      out.push_back(Operation{c, here, goal});
      continue;
    }
    if (here == kNoObject) continue;
    if (!full) {
      out.push_back(Operation{c, here, kNoObject});
    } else if (!productive_only) {
      for (int y : held_) out.push_back(Operation{c, here, y});
    }
  }
}

void MctsState::actions(std::vector<Operation>& out) const { candidates(out, false); }
void MctsState::productiveActions(std::vector<Operation>& out) const { candidates(out, true); }

double MctsState::apply(const Operation& op) {
  const Instance& inst = *inst_;
  const double d = cellDistance(inst, arm_, op.cell);
  arm_ = op.cell;
  const int goal = inst.goalObject(op.cell);
  misplaced_ -= content_[op.cell] != goal;
  if (op.pick != kNoObject) held_.insert(std::upper_bound(held_.begin(), held_.end(), op.pick), op.pick);
  if (op.place != kNoObject) held_.erase(std::lower_bound(held_.begin(), held_.end(), op.place));
  content_[op.cell] = op.place;
  misplaced_ += content_[op.cell] != goal;
  return d;
}

}  // namespace rearrange::lattice
