#pragma once
// Closed-loop execution of a tabletop plan (issue 14): the robot looks at the table before the
// first action and after every place, picks objects where it sees them, and recovers:
//   - before releasing, it looks at the object it holds (at release height) and shifts the tool
//     by the observed placement error, up to `place_adjustments` times (a real robot's visual
//     servoing at the place);
//   - after a release, an object seen more than `correct_mm` from where it was placed, or an
//     object already at its goal seen that far from it, is re-grasped where it is seen and
//     re-placed, at most `max_corrections` times per object;
//   - when an object it sees blocks the next place, or an action fails (grasp missed, object
//     dropped, collision), it re-plans the rest from the arrangement it sees, with
//     `replan_planner`, at most `max_replans` times.
// What the robot sees comes from a TableObserver: the true poses (physics) plus the
// perturbation's observation noise, or the pixels of an ID render (render/pixel_observer.h,
// wired by render::simulateTabletop), the same noise added.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rearrange::sim {

class World;

enum class ObserveMode { kPixels, kPhysics };
const char* observeModeName(ObserveMode mode);

struct ClosedLoopDef {
  ObserveMode observe = ObserveMode::kPixels;
  double correct_mm = -1;      // < 0: half the tolerance
  int max_corrections = 3;     // per object
  int max_replans = 3;         // per episode
  int place_adjustments = 2;   // looks before each release; 0: none
  std::string replan_planner = "trlb";
  // A re-plan runs this many planner iterations (deterministic: the same seed, the same plan),
  // and stops at the time limit whatever it has.
  std::uint64_t replan_iterations = 1;
  double replan_time_limit_s = 5.0;
  std::uint64_t replan_seed = 1;
};

// Where the robot sees each object (by instance index), in instance units of the table frame;
// nullopt where it cannot see it. Called with the world at rest; it must not change it.
using TableObserver = std::function<std::vector<std::optional<Eigen::Vector2d>>(const World& world)>;

// One re-grasp and re-place of an object (instance millimetres).
struct CorrectionRecord {
  int action = -1;     // the plan action after which it was made; -1: the final look
  int object = 0;      // id
  double observed_error_mm = 0;  // before the correction, from the observation
  double target[2] = {0, 0};     // where it was put back (instance units)
  bool completed = false;
};

struct ReplanRecord {
  int action = -1;          // index of the executed action sequence at which it re-planned
  std::string reason;       // blocked | grasp_failed | object_dropped | collision | ...
  std::string planner;
  std::string status;       // the planner's status (solved, failed, ...) or "error: ..."
  double planning_time_s = 0;
  int actions = 0;          // actions of the new plan
};

}  // namespace rearrange::sim
