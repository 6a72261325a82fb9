#pragma once
// When an anytime planner must stop: a wall-clock limit, an iteration budget, an external stop
// flag, or any combination (the first one reached wins). A cheap value type, after OMPL's
// PlannerTerminationCondition; the clock starts when the condition is constructed or restarted.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace rearrange {

class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  // No limit at all: only for planners that finish by themselves.
  Termination() : start_(Clock::now()) {}

  static Termination timeLimit(double seconds) { return Termination().withTimeLimit(seconds); }
  static Termination iterations(std::uint64_t budget) { return Termination().withIterations(budget); }

  Termination withTimeLimit(double seconds) const {
    Termination t = *this;
    t.time_limit_s_ = seconds;
    return t;
  }
  Termination withIterations(std::uint64_t budget) const {
    Termination t = *this;
    t.iteration_budget_ = budget;
    return t;
  }
  // The flag must outlive every copy of this condition.
  Termination withStopFlag(const std::atomic<bool>* flag) const {
    Termination t = *this;
    t.stop_flag_ = flag;
    return t;
  }
  // Restart the clock (the planner interface does this when solve() begins).
  Termination restarted() const {
    Termination t = *this;
    t.start_ = Clock::now();
    return t;
  }

  double elapsedSeconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }
  // Seconds left before the time limit (infinity without one).
  double remainingSeconds() const {
    return hasTimeLimit() ? time_limit_s_ - elapsedSeconds() : std::numeric_limits<double>::infinity();
  }
  bool timeExpired() const { return hasTimeLimit() && elapsedSeconds() >= time_limit_s_; }
  bool stopRequested() const { return stop_flag_ && stop_flag_->load(std::memory_order_relaxed); }
  bool iterationsExhausted(std::uint64_t done) const { return done >= iteration_budget_; }

  // True when the planner must stop after `iterations_done` iterations.
  bool shouldStop(std::uint64_t iterations_done) const {
    return iterationsExhausted(iterations_done) || stopRequested() || timeExpired();
  }
  // For inner sampling loops that do not count iterations.
  bool shouldStopNow() const { return stopRequested() || timeExpired(); }

  bool hasTimeLimit() const { return time_limit_s_ < std::numeric_limits<double>::infinity(); }
  bool hasIterationBudget() const { return iteration_budget_ != kNoBudget; }
  double timeLimitSeconds() const { return time_limit_s_; }
  std::uint64_t iterationBudget() const { return iteration_budget_; }

 private:
  static constexpr std::uint64_t kNoBudget = std::numeric_limits<std::uint64_t>::max();
  Clock::time_point start_;
  double time_limit_s_ = std::numeric_limits<double>::infinity();
  std::uint64_t iteration_budget_ = kNoBudget;
  const std::atomic<bool>* stop_flag_ = nullptr;
};

}  // namespace rearrange
