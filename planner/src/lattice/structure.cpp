#include "rearrange/lattice/structure.h"

#include <algorithm>
#include <stdexcept>

#include "rearrange/lattice/cost.h"

namespace rearrange::lattice {

int Cycle::maxCell() const { return *std::max_element(cells.begin(), cells.end()); }

std::optional<std::vector<Cycle>> nonTrivialCycles(const Instance& inst,
                                                   const std::function<bool()>& should_stop) {
  const int m = inst.cells();
  std::vector<char> seen(m + 1, 0);
  std::vector<Cycle> out;
  int since_poll = 0;
  // scanning cells in order makes cells[0] the smallest and sorts cycles by it
  for (int c = 1; c <= m; ++c) {
    if (seen[c] || inst.target(c) == c) continue;
    Cycle cyc;
    for (int x = c; !seen[x]; x = inst.target(x)) {
      if (++since_poll == 65536) {
        since_poll = 0;
        if (should_stop && should_stop()) return std::nullopt;
      }
      seen[x] = 1;
      cyc.cells.push_back(x);
    }
    out.push_back(std::move(cyc));
  }
  return out;
}

std::vector<Cycle> nonTrivialCycles(const Instance& inst) { return *nonTrivialCycles(inst, {}); }

int fixedPoints(const Instance& inst) {
  int f = 0;
  for (int c = 1; c <= inst.cells(); ++c) f += inst.target(c) == c;
  return f;
}

std::int64_t minOperations(const std::vector<Cycle>& cycles) {
  std::int64_t n = 0;
  for (const Cycle& c : cycles) n += c.size() + 1;
  return n;
}

std::int64_t minOperations(const Instance& inst) { return minOperations(nonTrivialCycles(inst)); }

double cycleTour(const Instance& inst, const Cycle& cycle) {
  double d = 0;
  const int n = cycle.size();
  for (int i = 0; i < n; ++i) d += cellDistance(inst, cycle.cells[i], cycle.cells[(i + 1) % n]);
  return d;
}

double displacement(const Instance& inst) {
  double d = 0;
  for (int c = 1; c <= inst.cells(); ++c) d += cellDistance(inst, c, inst.target(c));
  return d;
}

LowerBounds lowerBounds(const Instance& inst) {
  const std::vector<Cycle> cycles = nonTrivialCycles(inst);
  LowerBounds lb;
  lb.operations = minOperations(cycles);
  double farthest = 0, at_n_star = 0, disp = 0;
  for (const Cycle& c : cycles) {
    double nearest = cellDistance(inst, kRestCell, c.cells[0]);
    for (int x : c.cells) {
      const double d = cellDistance(inst, kRestCell, x);
      farthest = std::max(farthest, d);
      nearest = std::min(nearest, d);
    }
    const double tour = cycleTour(inst, c);
    disp += tour;
    at_n_star = std::max(at_n_star, tour + 2 * nearest);
  }
  lb.distance = std::max(2 * farthest, disp / inst.buffers());
  lb.distance_at_min_operations = std::max(lb.distance, at_n_star);
  lb.cost = inst.pickSwapCost() * static_cast<double>(lb.operations) + inst.travelCost() * lb.distance;
  return lb;
}

void requireOneDimensional(const Instance& inst, const char* what) {
  if (!inst.isOneDimensional())
    throw std::invalid_argument(std::string(what) + ": needs a 1 x m or m x 1 lattice, got " +
                                std::to_string(inst.rows()) + " x " + std::to_string(inst.cols()));
}

std::vector<CycleGroup> cycleGroups1D(const Instance& inst, const std::vector<Cycle>& cycles) {
  requireOneDimensional(inst, "cycleGroups1D");
  std::vector<CycleGroup> groups;
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const int lo = cycles[i].minCell(), hi = cycles[i].maxCell();
    // cells are distinct, so ranges overlap exactly when lo falls inside the open group
    if (groups.empty() || lo > groups.back().max_cell) {
      groups.push_back(CycleGroup{lo, hi, {}});
    } else {
      groups.back().max_cell = std::max(groups.back().max_cell, hi);
    }
    groups.back().cycles.push_back(static_cast<int>(i));
  }
  return groups;
}

std::int64_t uncoveredLength1D(const std::vector<CycleGroup>& groups) {
  if (groups.empty()) return 0;
  std::int64_t g = groups[0].min_cell - kRestCell;
  for (std::size_t i = 1; i < groups.size(); ++i) g += groups[i].min_cell - groups[i - 1].max_cell;
  return g;
}

double optimalSingleBufferDistance1D(const Instance& inst) {
  const std::vector<Cycle> cycles = nonTrivialCycles(inst);
  return displacement(inst) + 2.0 * static_cast<double>(uncoveredLength1D(cycleGroups1D(inst, cycles)));
}

double sweepDistance1D(const Instance& inst) {
  requireOneDimensional(inst, "sweepDistance1D");
  const std::vector<Cycle> cycles = nonTrivialCycles(inst);
  if (cycles.empty()) return 0;
  return displacement(inst) + 2.0 * (cycles.back().minCell() - kRestCell);
}

}  // namespace rearrange::lattice
