#pragma once
// A lattice rearrangement instance: a rows x cols lattice with one object per cell, an arm with
// k buffers, the pick-n-swap and travel costs, and start and goal arrangements. Cells are
// numbered 1..rows*cols row-major; cell c is at (row, col) = ((c-1) / cols, (c-1) % cols); objects
// are numbered 1..rows*cols. Instances are immutable values; Instance::create() checks every
// invariant and throws InputError naming the field ("start: not a permutation of 1..8 (object 3
// appears twice)").
#include <cstdint>
#include <string>
#include <vector>

namespace rearrange::lattice {

// Limits that separate absurd input from merely large input.
constexpr std::int64_t kMaxCells = 1000000;
constexpr int kMaxBuffers = 1024;
// pick_swap_cost and travel_cost: any plan the limits allow then costs far less than 1e300.
constexpr double kMaxUnitCost = 1e6;

// The definition a caller fills in; create() validates it.
struct InstanceDef {
  std::string name;               // optional, free text
  int rows = 1;                   // lattice shape, rows >= 1
  int cols = 1;                   // cols >= 1
  int buffers = 1;                // k: objects the arm may hold between operations, k >= 1
  double pick_swap_cost = 1.0;    // c_p, cost of one pick-n-swap operation, >= 0
  double travel_cost = 1.0;       // c_t, cost of one cell unit of arm travel, >= 0
  std::vector<int> start;         // start[c-1]: the object in cell c at the start
  std::vector<int> goal;          // goal[c-1]: the object that belongs in cell c
};

class Instance {
 public:
  // Field names in errors follow the JSON format ("shape[0]", "start", "pick_swap_cost").
  static Instance create(InstanceDef def);

  const std::string& name() const { return def_.name; }
  int rows() const { return def_.rows; }
  int cols() const { return def_.cols; }
  int cells() const { return def_.rows * def_.cols; }
  int buffers() const { return def_.buffers; }
  double pickSwapCost() const { return def_.pick_swap_cost; }
  double travelCost() const { return def_.travel_cost; }
  const std::vector<int>& start() const { return def_.start; }
  const std::vector<int>& goal() const { return def_.goal; }
  // A single row or a single column: distances are |a - b| in cell numbers.
  bool isOneDimensional() const { return def_.rows == 1 || def_.cols == 1; }

  // The object in `cell` at the start / in the goal (cells 1..cells()).
  int startObject(int cell) const { return def_.start[cell - 1]; }
  int goalObject(int cell) const { return def_.goal[cell - 1]; }
  // The cell where `object` belongs / starts (objects 1..cells()).
  int goalCell(int object) const { return goal_cell_[object]; }
  int startCell(int object) const { return start_cell_[object]; }
  // pi(c): the goal cell of the object that starts in cell c (one table: cycle walks over a
  // million cells are bound by their random reads).
  int target(int cell) const { return target_[cell]; }
  // lowerBounds(*this).cost, computed once by create(): reading an instance pays for it, not
  // every planner's clock (an O(m) cycle walk is a good part of a short limit at m = 10^6).
  double lowerBoundCost() const { return lower_bound_cost_; }

  const InstanceDef& definition() const { return def_; }

 private:
  explicit Instance(InstanceDef def);
  InstanceDef def_;
  std::vector<int> goal_cell_;   // indexed by object, [0] unused
  std::vector<int> start_cell_;  // indexed by object, [0] unused
  std::vector<int> target_;      // indexed by cell, [0] unused
  double lower_bound_cost_ = 0;
};

}  // namespace rearrange::lattice
