#include "greedy_buffer.h"

#include <limits>
#include <optional>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/sampling.h"

namespace example {
namespace tt = rearrange::tabletop;

namespace {

// One greedy pass; nothing when a blocked step finds no buffer or the limit comes.
std::optional<std::vector<tt::Action>> greedyPass(tt::SolveContext& ctx, int attempts) {
  const tt::Instance& inst = ctx.instance();
  const auto& disks = inst.disks();
  std::vector<tt::Vec2> at;
  for (const tt::Disk& d : disks) at.push_back(d.start);
  auto blocks = [&](std::size_t i, std::size_t j) {  // does object i sit on object j's goal?
    return i != j && tt::disksCollide(at[i], disks[i].radius, disks[j].goal, disks[j].radius);
  };
  auto done = [&](std::size_t i) { return tt::samePose(at[i], disks[i].goal); };
  std::vector<tt::Action> actions;
  tt::Vec2 arm = inst.robot().start;
  const std::size_t max_actions = 4 * disks.size() + 4;
  while (actions.size() < max_actions) {
    if (ctx.shouldStopNow()) return std::nullopt;
    std::optional<std::size_t> best;
    double best_distance = std::numeric_limits<double>::infinity();
    std::size_t blocker = 0, most_blocked = 0, remaining = 0;
    for (std::size_t j = 0; j < disks.size(); ++j) {
      if (done(j)) continue;
      ++remaining;
      bool free = true;
      std::size_t blocking = 0;
      for (std::size_t i = 0; i < disks.size(); ++i) {
        if (blocks(i, j)) free = false;
        if (blocks(j, i) && !done(i)) ++blocking;
      }
      if (free && (at[j] - arm).norm() < best_distance) best = j, best_distance = (at[j] - arm).norm();
      if (blocking >= most_blocked) blocker = j, most_blocked = blocking;
    }
    if (remaining == 0) return actions;
    std::size_t mover = 0;
    tt::Vec2 place;
    if (best) {
      mover = *best;
      place = disks[mover].goal;
    } else {
      mover = blocker;
      std::vector<tt::Circle> obstacles;
      for (std::size_t i = 0; i < disks.size(); ++i) {
        if (i != mover) obstacles.push_back({at[i], disks[i].radius});
        if (!done(i)) obstacles.push_back({disks[i].goal, disks[i].radius});
      }
      const auto buffer = tt::sampleFreePose(inst.table(), disks[mover].radius, obstacles, ctx.rng(), attempts);
      if (!buffer) return std::nullopt;
      place = *buffer;
    }
    actions.push_back({disks[mover].id, at[mover], place});
    at[mover] = place;
    arm = place;
  }
  return std::nullopt;
}

}  // namespace

rearrange::SolveStatus GreedyBufferPlanner::doSolve(tt::SolveContext& ctx) {
  for (int pass = 0; pass < passes_ && !ctx.shouldStop(); ++pass) {
    ctx.countIteration();
    if (auto actions = greedyPass(ctx, attempts_)) ctx.offer(*actions);
  }
  return rearrange::SolveStatus::kSolved;  // the context reports timed_out when nothing was offered
}

void registerGreedyBuffer() {
  tt::registerPlanner({"greedy-buffer",
                       "example: nearest free goal first, else the worst blocker to a sampled buffer",
                       {{"passes", rearrange::OptionType::kInt, "20", "greedy passes, each with fresh buffer samples"},
                        {"attempts", rearrange::OptionType::kInt, "200", "buffer samples per blocked step"}},
                       [](const rearrange::PlannerOptions& o) {
                         const std::int64_t passes = o.getInt("passes"), attempts = o.getInt("attempts");
                         if (passes < 1 || passes > 1000000) throw rearrange::InputError("passes: must be in [1, 1000000]");
                         if (attempts < 1 || attempts > 1000000)
                           throw rearrange::InputError("attempts: must be in [1, 1000000]");
                         return std::make_unique<GreedyBufferPlanner>(static_cast<int>(passes), static_cast<int>(attempts));
                       }});
}

}  // namespace example
