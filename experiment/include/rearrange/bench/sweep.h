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
#include <vector>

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
  // Asked before each start and at least every 0.2 s while runs go on, from the sweep's thread:
  // an answer other than empty (why) stops the sweep as a signal does, the running children
  // killed and reported interrupted with that message (the Python module's Ctrl-C).
  std::function<std::string()> stop_requested;
  // A spec with relative limits (time_limit_s.relative_to): the log of an earlier sweep of the
  // same spec and size holding every run of the reference (referenceRows). The reference is then
  // not run: its rows in this shard are copied from that log into this one, the others' limits
  // come from its mean times, and the sweep may be cut into shards whose merge is the whole log.
  std::string reference_path;
};

struct SweepResult {
  std::size_t runs_in_shard = 0;
  std::size_t resumed = 0;      // finished runs already in the log, skipped
  std::size_t from_reference = 0;  // the reference's rows copied from reference_path
  std::size_t ran = 0;          // runs done by this call and logged
  std::size_t failed = 0;       // logged runs (old or new) that crashed, were killed, erred or were invalid
  std::size_t interrupted = 0;  // runs stopped from outside: not logged, a resume runs them again
  int stop_signal = 0;          // the signal that stopped the sweep (0: it ran to the end)
  std::string stopped;          // why stop_requested stopped it (empty: it did not)
  // 128 + signal when stopped by one, 1 when stopped otherwise or when a run failed or was
  // interrupted, else 0.
  int exitCode() const;
};

// Throws InputError for a log that is not this sweep's, or that another process holds, and for
// jobs outside [1, kMaxJobs].
constexpr int kMaxJobs = 256;
SweepResult runSweep(const Spec& spec, const SweepDef& def);

// The rows of the reference's runs (every one, in the sweep's order) from the log `path` of a
// sweep of `spec` at `size` (the header's spec and size must be these; its rows are checked as a
// resume checks them). InputError naming --reference for a spec without relative limits, a log
// of another sweep, one that lacks a run of the reference (it names how many and the first) or
// one whose reference runs of a cell all failed (no time to take a multiple of).
std::vector<Json> referenceRows(const Spec& spec, const std::string& size, const std::string& path);

// A logged run that counts against the sweep: crashed, killed, error, or solved with a plan the
// validator rejected.
bool isFailure(const Json& row);

}  // namespace rearrange::bench
