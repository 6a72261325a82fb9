#include "rearrange/lattice/generator.h"

#include <numeric>

#include "rearrange/common/input_error.h"

namespace rearrange::lattice {

Instance generateInstance(const GeneratorDef& def, Rng& rng) {
  InstanceDef d;
  d.rows = def.rows;
  d.cols = def.cols;
  d.buffers = def.buffers;
  d.pick_swap_cost = def.pick_swap_cost;
  d.travel_cost = def.travel_cost;
  // check the shape before allocating rows * cols
  if (def.rows >= 1 && def.cols >= 1 && static_cast<std::int64_t>(def.rows) * def.cols <= kMaxCells) {
    const int m = def.rows * def.cols;
    d.goal.resize(m);
    std::iota(d.goal.begin(), d.goal.end(), 1);
    d.start = d.goal;
    shuffle(d.start, rng);
  }
  return Instance::create(std::move(d));
}

}  // namespace rearrange::lattice
