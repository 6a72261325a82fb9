#include "rearrange/sim/closed_loop.h"

namespace rearrange::sim {

const char* observeModeName(ObserveMode mode) { return mode == ObserveMode::kPixels ? "pixels" : "physics"; }

}  // namespace rearrange::sim
