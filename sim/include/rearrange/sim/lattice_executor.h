#pragma once
// Executes a lattice plan with the KR5 arm and the k-buffer cup tool (lattice_tool.h) in a fresh
// Bullet world and judges, cell by cell, which object really ends up where.
//
// The arm stands at the middle of the tray's y = 0 side (the tabletop mount) and carries the
// tool at one working height, with the cups retracted: every held object then hangs above the
// stored ones and the walls. Per operation (cell, pick, place):
//   pick:  move the free cup over the cell -> lower it until it touches the stored object ->
//          attach -> retract it;
//   place: move the cup that holds `place` over the cell (less the object's offset in the
//          cup) -> lower it until the object is just above the floor -> release -> retract.
// A pick-n-swap does both at the cell, pick first. Arm moves are straight lines of the cup's
// tip at the working height turned into joint waypoints by IK; cup strokes are joint moves;
// both are timed with velocity and acceleration limits (trajectory.h). At the end the world
// runs until every object is at rest, then a quarter second more to check that they stay.
#include <string>
#include <vector>

#include "rearrange/common/json_reader.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/robots/presets.h"
#include "rearrange/sim/executor.h"
#include "rearrange/sim/lattice_tool.h"
#include "rearrange/sim/perturbation.h"
#include "rearrange/sim/world.h"

namespace rearrange::sim {

// Motion, timing, physics and observers: EpisodeDef (episode_def.h); tolerance_mm: a cell is
// correct when its object is this close to its centre; kPlaced follows each operation, with its
// index. Perturbations: the lattice takes grasp_offset_mm and observation_mm, in world mm like
// every lattice length.
struct LatticeSimConfig : EpisodeDef {
  double cell_size = 0;               // [m]; 0: LatticeTray::sized's default for the instance
  double cup_speed = 0.08;            // [m/s] stroke moves
  double cup_acceleration = 1.0;      // [m/s^2]
  double fine_tool_speed = 0.05;      // [m/s] small corrections over a cell
  double rest_motion = 1e-4;          // [m] at rest: moved less during the final 0.25 s
  // [s] wall clock for the whole run, world building included; 0: none. When it runs out the
  // run stops at the next physics step: report.timed_out, a fatal "time_limit" failure.
  double time_limit_s = 0;
};

struct CellResult {
  int cell = 0;
  int expected = 0;               // the goal object
  int found = 0;                  // the object whose centre lies in the cell, 0 when none
  double position_error_mm = 0;   // found object's centre to the cell centre, world mm
  bool upright = false;           // the found object stands on the floor
  bool at_rest = false;           // and moved less than rest_motion in the final 0.25 s
  bool correct = false;           // found == expected alone in the cell, within tolerance, upright, at rest
  // with a perturbation: the found object's position error as observed (observation_mm noise)
  std::optional<double> observed_position_error_mm;
};

struct OperationResult {
  int index = 0;
  int cell = 0;
  int pick = 0, place = 0;        // objects, 0 for none
  int pick_cup = -1, place_cup = -1;
  double sim_time_s = 0;
  bool completed = false;
};

// action: the operation's index into the plan
using LatticeFailure = Failure;

// What one perturbed lattice episode drew (world mm).
struct LatticePerturbationRecord {
  Perturbation definition;
  std::uint64_t seed = 0;
  struct Grasp {
    int operation = 0;
    int cup = 0;
    Eigen::Vector2d offset_mm{0, 0};  // the cup's miss: cup axis - the cell centre it aimed at
  };
  std::vector<Grasp> grasps;
};

struct LatticeSimReport {
  std::string model;
  bool success = false;  // every operation done, every cell correct, nothing held
  double tolerance_mm = 5;
  int cups = 0;
  double cell_size_m = 0;
  double max_position_error_mm = 0;
  std::vector<CellResult> cells;
  std::vector<OperationResult> operations;
  double sim_time_s = 0;
  double wall_time_s = 0;
  SimTiming timing;  // where wall_time_s went (not in the JSON)
  long steps = 0;
  double time_step_s = 0;
  // WorldDef::robot_dynamics; the JSON has "robot_dynamics" only when kinematic (the bytes of
  // a default run stay as they were)
  RobotDynamics robot_dynamics = RobotDynamics::kMultibody;
  std::vector<LatticeFailure> failures;
  bool timed_out = false;  // config.time_limit_s ran out; the report is incomplete
  std::optional<LatticePerturbationRecord> perturbation;  // with LatticeSimConfig::perturbation
};

// Throws InputError for plans the tool cannot attempt at all (more than 8 buffers).
LatticeSimReport simulateLatticePlan(const lattice::Instance& instance, const lattice::Plan& plan,
                                     const LatticeSimConfig& config = {});

Json latticeReportToJson(const LatticeSimReport& report);

}  // namespace rearrange::sim
