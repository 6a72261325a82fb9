#pragma once
// A planner of one's own: greedy with buffers. Each step moves, among the objects not yet at
// their goals, the one whose goal is free and nearest the arm; when every such goal is blocked,
// the object blocking the most goals goes to a sampled buffer pose clear of every object and
// every unreached goal. It makes `passes` such plans with fresh samples (or fewer, at the limit)
// and offers each; the context keeps the cheapest valid one.
#include <memory>

#include "rearrange/tabletop/planner.h"

namespace example {

class GreedyBufferPlanner : public rearrange::tabletop::Planner {
 public:
  GreedyBufferPlanner(int passes, int attempts) : passes_(passes), attempts_(attempts) {}
  std::string name() const override { return "greedy-buffer"; }

 protected:
  rearrange::SolveStatus doSolve(rearrange::tabletop::SolveContext& ctx) override;

 private:
  int passes_;
  int attempts_;  // buffer samples per blocked step
};

// Adds "greedy-buffer" (options passes=INT, attempts=INT) to the tabletop registry.
void registerGreedyBuffer();

}  // namespace example
