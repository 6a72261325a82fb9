#pragma once
// Random lattice instances: the start is a uniformly random permutation (our own Fisher-Yates
// from common/rng.h, so a seed gives the same instance everywhere), the goal is ordered
// (object o belongs in cell o).
#include "rearrange/common/rng.h"
#include "rearrange/lattice/instance.h"

namespace rearrange::lattice {

struct GeneratorDef {
  int rows = 1;
  int cols = 8;
  int buffers = 1;
  double pick_swap_cost = 1.0;
  double travel_cost = 1.0;
};

// Throws InputError (via Instance::create) for invalid definitions.
Instance generateInstance(const GeneratorDef& def, Rng& rng);

}  // namespace rearrange::lattice
