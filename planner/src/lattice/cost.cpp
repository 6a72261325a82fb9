#include "rearrange/lattice/cost.h"

#include <cmath>

namespace rearrange::lattice {

double cellDistance(int cols, int a, int b) {
  return offsetDistance((a - 1) / cols - (b - 1) / cols, (a - 1) % cols - (b - 1) % cols);
}

double planDistance(const Instance& inst, const std::vector<Operation>& ops) {
  double d = 0;
  int at = kRestCell;
  for (const Operation& op : ops) {
    d += cellDistance(inst, at, op.cell);
    at = op.cell;
  }
  return d + cellDistance(inst, at, kRestCell);
}

PlanCost planCost(const Instance& inst, const std::vector<Operation>& ops) {
  PlanCost c;
  c.operations = static_cast<std::int64_t>(ops.size());
  c.distance = planDistance(inst, ops);
  c.total = inst.pickSwapCost() * static_cast<double>(c.operations) + inst.travelCost() * c.distance;
  return c;
}

}  // namespace rearrange::lattice
