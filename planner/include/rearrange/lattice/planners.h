#pragma once
// The concrete lattice planners; the registry (latticePlanners()) is how callers reach them.
#include <memory>

#include "rearrange/common/options.h"
#include "rearrange/lattice/planner.h"

namespace rearrange::lattice {

// `single`: one buffer, N = N*. 1D: cycle following with cycle switching, distance D*_1
// (optimal). 2D: cycle following with arborescence splicing. Offers the sweep plan first, so a
// plan exists even when stopped early.
std::unique_ptr<Planner> makeSinglePlanner(const PlannerOptions& options);

// `sweep`: cycle following without switching (each cycle run from rest, entered at and ordered
// by its smallest cell),
// the baseline.
std::unique_ptr<Planner> makeSweepPlanner(const PlannerOptions& options);

}  // namespace rearrange::lattice
