#pragma once
// Executes a tabletop plan with a simulated robot in a fresh Bullet world and judges where the
// objects really end up.
//
// Per action: (mobile: drive to the action's pick_stand, else the perimeter stop closest to the
// pick) -> approach above the
// pick at the safe height -> descend until the cup touches the disk -> attach -> lift above
// every object -> (mobile: drive to its place_stand, else the stop closest to the place) -> transport -> descend ->
// release -> retreat. Approach, descent, lift, transport and retreat are straight Cartesian
// paths of the tool (cup pointing down) turned into joint waypoints by IK, then timed with
// velocity and acceleration limits (trajectory.h). At the end the world runs until every disk
// is at rest.
//
// Scale: the world is the instance scaled by world_scale (positions, radii, disk height and
// clearances alike; gravity is not scaled). All lengths in the report are instance units
// (millimetres of the instance for goal errors), so reports compare with the planner's costs.
// An instance with robot.reach is scaled so that its reach is what the mobile arm verifiably
// reaches from a stand (SimConfig::stand_reach), unless world_scale is given explicitly.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rearrange/common/json_reader.h"
#include "rearrange/robots/presets.h"
#include "rearrange/robots/stand_reach.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"
#include "rearrange/sim/closed_loop.h"
#include "rearrange/sim/episode_def.h"
#include "rearrange/sim/failure.h"
#include "rearrange/sim/fault.h"
#include "rearrange/sim/perturbation.h"
#include "rearrange/sim/world.h"

namespace rearrange::sim {

struct SimConfig : EpisodeDef {
  // world metres per instance unit: 0.4 puts the default 1 m table within the KR5's reach
  double world_scale = 0.4;
  // An instance with robot.reach (mobile) is executed at world_scale = stand_reach / reach, so
  // that its reach is what the arm verifiably reaches from a stand; false: world_scale as given
  // (the CLI's --world-scale and Python's world_scale clear it). Instances without reach: no effect.
  bool scale_to_reach = true;
  double stand_reach = robots::kMobileKr5StandReach;  // [m] from a stand (robots/stand_reach.h)
  double disk_height = 0.04;          // instance units (world: 0.016 m at the default scale)
  double disturb_mm = 2.0;            // an object not handled that moves more is "disturbed"
  double clearance = 0.05;            // instance units carried disk bottom above other disk tops
  double base_acceleration = 0.5;     // [m/s^2, rad/s^2] mobile base joints
  double slow_tool_speed = 0.05;      // [m/s] descent, lift, retreat
  robots::MobileBaseDef mobile;
  robots::SuctionCup cup;
  // Closed-loop execution (closed_loop.h); absent: the plan is replayed open loop, as before.
  std::optional<ClosedLoopDef> closed_loop;
  // What the robot sees in closed loop; empty: the true poses. render::simulateTabletop sets
  // the pixel observer when closed_loop->observe is kPixels and none is given.
  TableObserver table_observer;
  // Provoked faults (fault.h: tests of recovery), applied whatever the loop.
  std::vector<Fault> faults;
};

struct ObjectResult {
  int id = 0;
  Eigen::Vector3d final{0, 0, 0};  // x, y (instance units), yaw [rad]
  double goal_error_mm = 0;
  bool disturbed = false;
  bool at_rest = true;
  bool on_table = true;
  // with a perturbation: the final position as observed (observation_mm noise), and its error
  std::optional<Eigen::Vector2d> observed;
  double observed_goal_error_mm = 0;
  int corrections = 0;        // closed loop: re-grasps and re-places of this object
  int place_adjustments = 0;  // closed loop: tool shifts before its releases
};

struct ActionResult {
  int index = 0;
  int object = 0;
  double sim_time_s = 0;
  double ee_path = 0;    // instance units
  double base_path = 0;  // instance units
  bool completed = false;
};

// What one perturbed episode drew (instance millimetres).
struct PerturbationRecord {
  Perturbation definition;
  std::uint64_t seed = 0;
  struct Object {
    int id = 0;
    Eigen::Vector2d start_offset_mm{0, 0};
    int start_attempts = 0;
    bool start_kept_nominal = false;
    std::optional<double> friction, mass_scale;
  };
  struct Grasp {
    int action = 0;
    Eigen::Vector2d offset_mm{0, 0};  // the cup's miss: cup axis - where the robot aimed
  };
  struct BaseStop {
    int action = 0;
    Eigen::Vector2d error_mm{0, 0};  // where the base stopped - where it believes it stopped
  };
  std::vector<Object> objects;
  std::vector<Grasp> grasps;
  std::vector<BaseStop> base_stops;  // mobile, each stop the base drove to
};

struct SimReport {
  std::string robot;  // stationary | mobile
  std::string model;
  bool success = false;
  double tolerance_mm = 5;
  double max_goal_error_mm = 0;
  double median_goal_error_mm = 0;
  std::vector<ObjectResult> objects;
  std::vector<ActionResult> actions;  // as executed: closed loop, re-planned ones included, corrections not
  double ee_path = 0;       // executed planar tool path, instance units
  double base_path = 0;     // executed planar base path, instance units
  double model_travel = 0;  // the planner's cost model travel of the plan (with its stands)
  // Mobile, and the instance has robot.reach or the plan stands: the JSON then has
  // base_travel_ratio (base_path / model_travel); base_corners and base_corner_path_m, the
  // executed path's quarter circles of radius clearance round the corners it passed (what a base
  // that keeps its clearance drives beyond the perimeter travel the cost model measures);
  // model_corners, the corners the plan's way round the table passes, and model_base_path_m =
  // model_travel + their quarter circles, the path the plan asks of such a base; and
  // base_path_ratio = base_path / model_base_path.
  bool stands = false;
  int base_corners = 0;
  double base_corner_path = 0;  // instance units
  int model_corners = 0;
  double model_base_path = 0;   // instance units
  double sim_time_s = 0;
  double wall_time_s = 0;
  SimTiming timing;  // where wall_time_s went (not in the JSON)
  long steps = 0;
  double world_scale = 0.4;
  double time_step_s = 0;
  // WorldDef::robot_dynamics; the JSON has "robot_dynamics" only when kinematic (the bytes of
  // a default run stay as they were)
  RobotDynamics robot_dynamics = RobotDynamics::kMultibody;
  std::vector<Failure> failures;
  std::optional<PerturbationRecord> perturbation;  // with SimConfig::perturbation
  std::vector<Fault> faults;                       // SimConfig::faults; the JSON has them when any
  // closed loop only (SimConfig::closed_loop); the JSON has them only then
  std::optional<ObserveMode> observed_by;
  std::vector<CorrectionRecord> corrections;
  std::vector<ReplanRecord> replans;
};

// The world scale an episode of `instance` runs at under `config` (scale_to_reach above).
double worldScaleFor(const tabletop::Instance& instance, const SimConfig& config);
// config with that world scale and scale_to_reach false.
SimConfig scaledFor(const tabletop::Instance& instance, SimConfig config);

SimReport simulatePlan(const tabletop::Instance& instance, const tabletop::Plan& plan,
                       const SimConfig& config = {});

Json reportToJson(const SimReport& report);

}  // namespace rearrange::sim
