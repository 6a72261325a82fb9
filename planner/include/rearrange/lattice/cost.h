#pragma once
// Lattice geometry and the plan cost J = c_p * N + c_t * distance, where the arm starts and ends
// at the rest cell (cell 1) and distances are Euclidean between cell centres in cell units.
#include <cmath>
#include <cstdlib>
#include <vector>

#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"

namespace rearrange::lattice {

constexpr int kRestCell = 1;

// Euclidean length of an offset of dr rows and dc columns; exact for axis-aligned moves, so 1D
// distances are integers.
inline double offsetDistance(int dr, int dc) {
  if (dr == 0) return std::abs(dc);
  if (dc == 0) return std::abs(dr);
  return std::sqrt(static_cast<double>(dr) * dr + static_cast<double>(dc) * dc);
}

// Euclidean distance between cells a and b (1-based, row-major) of a lattice `cols` wide.
double cellDistance(int cols, int a, int b);
inline double cellDistance(const Instance& inst, int a, int b) { return cellDistance(inst.cols(), a, b); }

// rest -> ops[0].cell -> ... -> ops.back().cell -> rest; 0 for no operations.
double planDistance(const Instance& inst, const std::vector<Operation>& ops);
PlanCost planCost(const Instance& inst, const std::vector<Operation>& ops);

}  // namespace rearrange::lattice
