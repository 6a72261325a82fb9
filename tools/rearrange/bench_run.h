#pragma once
// One run of a sweep: build the run's instance (seeded, or a public-suite pair), a fresh
// planner, solve under the run's limits with its own seed, re-check the plan with the
// validator, and describe the outcome as one typed log row (docs/results.md lists the fields).
//
// runIsolated() does this in a forked child, so its peak memory is the child's own (wait4), and
// a crash or a hang (killed past twice the time limit plus a grace period) becomes a row with
// status "crashed" or "killed" instead of the end of the sweep.
#include "bench_spec.h"

namespace rearrange::cli::bench {

Json runInProcess(const Spec& spec, const RunDef& run);
Json runIsolated(const Spec& spec, const RunDef& run);

// The row fields that measure time or memory, so differ between repeats of the same run.
const std::vector<std::string>& timingFields();

}  // namespace rearrange::cli::bench
