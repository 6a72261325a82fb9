#pragma once
// A whole sweep: every run of a spec (or one shard of it), each isolated in a forked child
// (run.h), into a resumable log (log.h) or a stream. This is what `rearrange bench SPEC` does,
// and what a program of one's own calls after registering its planners
// (tabletop::registerPlanner, lattice::registerPlanner): the children inherit the registry, so
// registered planners run beside the built-in ones under the same validator and limits.
//
//   const bench::Spec spec = bench::readSpec("my_sweep.json", "");
//   bench::SweepDef def;
//   def.log_path = "my_sweep.jsonl";
//   const bench::SweepResult result = bench::runSweep(spec, def);
//   return result.exitCode();
#include <functional>
#include <iosfwd>
#include <string>

#include "rearrange/bench/spec.h"

namespace rearrange::bench {

struct SweepDef {
  std::string spec_path;  // as the log header names the spec (informational)
  std::string size;       // the size the spec was read at (empty: top level)
  Shard shard;            // 1/1: the whole sweep
  // Runs at once, each still in its own child with its own seed; the log gets the same set of
  // rows whatever this is (in the order they finish), written by one writer. Time-limited
  // planners that share cores are slower than alone: more jobs than cores draws a warning.
  int jobs = 1;
  // The log: resumed when it holds runs of this sweep (same spec, size and shard), started when
  // absent, empty or holding only a header cut short; anything else is refused (InputError).
  // Held under an exclusive lock for the whole sweep. Empty: header and rows go to `stream`.
  std::string log_path;
  std::ostream* stream = nullptr;    // default std::cout
  std::ostream* messages = nullptr;  // torn tails, interrupted runs; default std::cerr
  // Called after each run this call did (logged or interrupted), with the counts so far; one
  // call at a time, whatever `jobs` is.
  std::function<void(const RunDef&, const Json& row, const struct SweepResult& so_far)> on_run;
  // While the sweep runs, SIGINT, SIGTERM and SIGHUP stop it (the running child is killed and
  // reported interrupted) instead of killing the process.
  bool stop_on_signals = true;
};

struct SweepResult {
  std::size_t runs_in_shard = 0;
  std::size_t resumed = 0;      // finished runs already in the log, skipped
  std::size_t ran = 0;          // runs done by this call and logged
  std::size_t failed = 0;       // logged runs (old or new) that crashed, were killed, erred or were invalid
  std::size_t interrupted = 0;  // runs stopped from outside: not logged, a resume runs them again
  int stop_signal = 0;          // the signal that stopped the sweep (0: it ran to the end)
  // 128 + signal when stopped, 1 when a run failed or was interrupted, else 0.
  int exitCode() const;
};

// Throws InputError for a log that is not this sweep's, or that another process holds, and for
// jobs outside [1, kMaxJobs].
constexpr int kMaxJobs = 256;
SweepResult runSweep(const Spec& spec, const SweepDef& def);

// A logged run that counts against the sweep: crashed, killed, error, or solved with a plan the
// validator rejected.
bool isFailure(const Json& row);

}  // namespace rearrange::bench
