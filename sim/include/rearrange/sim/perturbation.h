#pragma once
// Seeded perturbations of an executed episode (issue 14): where objects really start, how far the
// cup misses at each grasp, where a mobile base really stops, how noisy observations are, and
// per-object friction and mass. Lengths are instance millimetres, like every report.
//
// Each kind draws from its own stream, derived from the episode's seed (deriveSeed(seed, kind)),
// so adding one kind to a file never changes what the others draw. The draws an episode made
// are written into its report ("perturbation", docs/formats.md), so a report says exactly what
// happened. Normal deviates are ours (Box-Muller over uniform01), like every distribution here.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "rearrange/common/json_reader.h"
#include "rearrange/common/rng.h"
#include "rearrange/tabletop/instance.h"

namespace rearrange::sim {

struct Range {
  double lo = 0, hi = 0;
};

struct Perturbation {
  double start_pose_mm = 0;     // std of each horizontal component of every object's start offset
  double grasp_offset_mm = 0;   // std of each horizontal component of the cup's miss at a grasp
  double base_pose_mm = 0;      // std of each horizontal component of a mobile base's stop error
  double observation_mm = 0;    // std of each horizontal component of observation noise
  std::optional<Range> friction;    // per object, uniform; absent: the world's disk friction
  std::optional<Range> mass_scale;  // per object, uniform factor on the mass; absent: 1
};

// Which executor a perturbation file is read for: the lattice takes grasp_offset_mm and
// observation_mm only, and any other field is an error there.
enum class PerturbationFamily { kTabletop, kLattice };

// Strict reading: every field optional, an unknown field, a wrong type, a negative or
// non-finite deviation, or a range that is not [lo, hi] with lo <= hi (friction >= 0,
// mass_scale > 0) is an InputError naming the field ("PATH.grasp_offset_mm: ...").
Perturbation perturbationFromJson(const Json& j, const std::string& path, PerturbationFamily family);
Perturbation readPerturbationFile(const std::string& path, PerturbationFamily family);
Json perturbationToJson(const Perturbation& p);

// The streams of one episode's perturbations.
enum class PerturbationStream : std::uint64_t {
  kStartPose = 0,
  kGraspOffset = 1,
  kBasePose = 2,
  kObservation = 3,
  kFriction = 4,
  kMassScale = 5,
};
Rng perturbationRng(std::uint64_t seed, PerturbationStream stream);

// A standard normal deviate (Box-Muller, one of the pair).
double standardNormal(Rng& rng);
// Two independent N(0, std^2) components; exactly zero, drawing nothing, when std is 0.
Eigen::Vector2d normal2(Rng& rng, double std);

// Tries per object before its start offset is given up (zero offset) in start-pose sampling.
inline constexpr int kStartPoseAttempts = 100;

struct StartDraw {
  Eigen::Vector2d offset{0, 0};  // instance units: real start - the instance's start
  int attempts = 0;              // draws made for this object
  bool kept_nominal = false;     // every draw was rejected: the object starts where the instance says
};

// Real start offsets of every object (in instance order), each component N(0, (std_mm/1000)^2).
// Objects are drawn in order; a draw is rejected when the disk would leave the table or collide
// (geometry.h) with an earlier object's real start or a later object's instance start, and is
// redrawn up to kStartPoseAttempts times, after which the object keeps its instance start. Since
// instance starts never collide, the result is always collision-free and on the table.
std::vector<StartDraw> drawStartOffsets(const tabletop::Instance& instance, double std_mm, Rng& rng);

}  // namespace rearrange::sim
