#pragma once
// What both executors (executor.h: tabletop, lattice_executor.h: lattice) take alike: motion
// limits, timing, physics, the arm's mount, observers and perturbations. Each executor's config
// derives from it and adds its own.
#include <cstdint>
#include <functional>
#include <optional>

#include "rearrange/robots/presets.h"
#include "rearrange/sim/perturbation.h"
#include "rearrange/sim/world.h"

namespace rearrange::sim {

// Moments an observer (evidence rendering, logging) is shown the world.
enum class SimEvent { kStart, kStep, kPlaced, kEnd };
// `action` is the plan index being executed (-1 outside actions). The world must not be changed.
using SimObserver = std::function<void(SimEvent event, int action, const World& world)>;

// Where an episode's wall time went, for benchmarks (sim_bench): kept out of the JSON reports,
// whose reruns are byte-identical apart from wall_time_s. The rest of wall_time_s is the
// executor's own bookkeeping (and, before the first step, building the world).
struct SimTiming {
  double physics_s = 0;     // World::step: Bullet's collision detection and constraint solver
  double motion_s = 0;      // IK and trajectories: every tool pose solved, every path built
  double monitoring_s = 0;  // the per-step checks: divergence, contacts, held and disturbed objects
  double observers_s = 0;   // the observer (evidence frames, replays, logs)
};

struct EpisodeDef {
  double tolerance_mm = 5.0;          // success: every object within this of its goal
  double joint_speed_fraction = 0.5;  // of the URDF velocity limits
  double joint_acceleration = 4.0;    // [rad/s^2] arm joints
  double tool_speed = 0.25;           // [m/s] transport
  double waypoint_spacing = 0.005;    // [m] along straight tool paths
  double dwell_s = 0.1;               // [s] after attach and after release
  double settle_max_s = 3.0;          // [s] at the end
  double rest_speed = 1e-3;           // [m/s] an object is at rest below this
  double contact_depth = 1e-4;        // [m] penetration that counts as touching
  WorldDef world;                     // physics (sizes set by the executor)
  robots::StationaryMount mount;      // the stationary arm's pedestal
  // Called at the start, every observer_period_s of simulated time, after each place and at
  // the end (after the final settle). Observing never changes the physics.
  SimObserver observer;
  double observer_period_s = 0.1;     // [s] simulated
  // Perturbations of this episode (perturbation.h), drawn from streams of perturbation_seed.
  // Absent: a perfect world, and the report has no "perturbation" (the bytes of an unperturbed
  // run). Present with every field zero: the same physics.
  std::optional<Perturbation> perturbation;
  std::uint64_t perturbation_seed = 1;
};

}  // namespace rearrange::sim
