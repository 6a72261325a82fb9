#include "rearrange/lattice/instance.h"

#include <cmath>
#include <sstream>

#include "rearrange/common/input_error.h"
#include "rearrange/lattice/structure.h"

namespace rearrange::lattice {
namespace {

std::string num(double x) {
  std::ostringstream ss;
  ss.precision(10);
  ss << x;
  return ss.str();
}

void requireCost(double x, const char* field) {
  if (!std::isfinite(x)) throw InputError(std::string(field) + ": must be finite, got " + num(x));
  if (x < 0) throw InputError(std::string(field) + ": must be non-negative, got " + num(x));
  if (x > kMaxUnitCost)
    throw InputError(std::string(field) + ": must be at most " + num(kMaxUnitCost) + ", got " + num(x));
}

// Fills cell_of[object] = cell; throws naming `field` unless `arr` is a permutation of 1..m.
void checkPermutation(const std::vector<int>& arr, int m, const char* field,
                      std::vector<int>& cell_of) {
  const std::string head = std::string(field) + ": not a permutation of 1.." + std::to_string(m);
  if (static_cast<std::int64_t>(arr.size()) != m)
    throw InputError(std::string(field) + ": must have " + std::to_string(m) + " elements (rows * cols), got " +
                     std::to_string(arr.size()));
  cell_of.assign(m + 1, 0);
  for (int c = 1; c <= m; ++c) {
    const int o = arr[c - 1];
    if (o < 1 || o > m)
      throw InputError(head + " (" + field + "[" + std::to_string(c - 1) + "] is " + std::to_string(o) + ")");
    if (cell_of[o] != 0) throw InputError(head + " (object " + std::to_string(o) + " appears twice)");
    cell_of[o] = c;
  }
}

}  // namespace

Instance::Instance(InstanceDef def) : def_(std::move(def)) {}

Instance Instance::create(InstanceDef def) {
  if (def.rows < 1) throw InputError("shape[0]: must be at least 1, got " + std::to_string(def.rows));
  if (def.cols < 1) throw InputError("shape[1]: must be at least 1, got " + std::to_string(def.cols));
  const std::int64_t m = static_cast<std::int64_t>(def.rows) * def.cols;
  if (m > kMaxCells)
    throw InputError("shape: at most " + std::to_string(kMaxCells) + " cells, got " + std::to_string(def.rows) +
                     " x " + std::to_string(def.cols));
  if (def.buffers < 1) throw InputError("buffers: must be at least 1, got " + std::to_string(def.buffers));
  if (def.buffers > kMaxBuffers)
    throw InputError("buffers: at most " + std::to_string(kMaxBuffers) + ", got " + std::to_string(def.buffers));
  requireCost(def.pick_swap_cost, "pick_swap_cost");
  requireCost(def.travel_cost, "travel_cost");
  std::vector<int> start_cell, goal_cell;
  checkPermutation(def.start, static_cast<int>(m), "start", start_cell);
  checkPermutation(def.goal, static_cast<int>(m), "goal", goal_cell);
  Instance inst(std::move(def));
  inst.start_cell_ = std::move(start_cell);
  inst.goal_cell_ = std::move(goal_cell);
  inst.target_.assign(static_cast<std::size_t>(m) + 1, 0);
  for (int c = 1; c <= m; ++c) inst.target_[c] = inst.goal_cell_[inst.def_.start[c - 1]];
  inst.lower_bound_cost_ = lowerBounds(inst).cost;
  return inst;
}

}  // namespace rearrange::lattice
