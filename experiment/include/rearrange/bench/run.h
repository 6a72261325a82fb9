#pragma once
// One run of a sweep: build the run's instance (seeded, or a public-suite pair), a fresh
// planner, solve under the run's limits with its own seed, re-check the plan with the
// validator, and describe the outcome as one typed log row (docs/results.md lists the fields).
//
// runIsolated() does this in a forked child, so its peak memory is the child's own (wait4), and
// a crash or a hang (killed past twice the time limit plus a grace period) becomes a row with
// status "crashed" or "killed" instead of the end of the sweep.
#include <functional>
#include <string>
#include <vector>

#include "rearrange/bench/spec.h"

namespace rearrange::bench {

Json runInProcess(const Spec& spec, const RunDef& run);
// `close_in_child`: a descriptor the child must not keep (the locked log). The child dies with
// the sweep (PR_SET_PDEATHSIG), so a killed sweep leaves no run behind.
Json runIsolated(const Spec& spec, const RunDef& run, int close_in_child = -1);

// Runs `runs` isolated, up to `jobs` children at once, all forked and watched from the calling
// thread: fork() in a process with other threads can leave the child waiting forever on a lock
// one of them held (the sanitizers' allocator is one such lock). `stop` is asked before each
// start and at least every 0.2 s while children run; once it says why the sweep stops (not
// empty), no run starts and the running children are killed, their rows "interrupted" with that
// message. `on_row` gets each run's row as the run ends, in the order they end. Children still
// running when a callback throws are killed.
void runIsolatedPool(const Spec& spec, const std::vector<const RunDef*>& runs, int jobs,
                     int close_in_child, const std::function<std::string()>& stop,
                     const std::function<void(const RunDef&, const Json&)>& on_row);

// A run stopped from outside, by a signal the runner did not send (to the child, or to the sweep
// itself: see StopOnSignals), gets status "interrupted". Such rows are never logged, so resuming
// runs them again; a crash the child caused itself (SIGSEGV, SIGABRT, ...) stays "crashed".
bool isInterrupted(const Json& row);

// While alive, SIGINT, SIGTERM and SIGHUP stop the sweep instead of killing it: the running
// child is killed and reported interrupted, and signal() says which signal came (0: none).
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
  static int signal();
};

// The row fields that measure time or memory, so differ between repeats of the same run.
const std::vector<std::string>& timingFields();

}  // namespace rearrange::bench
