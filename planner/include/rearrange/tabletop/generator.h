#pragma once
// Random instances. Tabletop: n disks of one radius r = sqrt(D * W * H / (pi * n)) at density D,
// start and goal each an independent random valid arrangement. Works up to D = 0.6: random
// sequential placement first and, where that stalls, a relaxation that pushes overlapping disks
// apart (see docs/formats.md). Reproducible from the caller's generator.
#include <optional>
#include <string>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/tabletop/instance.h"

namespace rearrange::tabletop {

struct GeneratorDef {
  int objects = 10;                   // n
  double density = 0.2;               // D: total disk area / table area, in (0, 0.7]
  Table table;                        // [m]
  RobotType robot = RobotType::kStationary;
  std::optional<Vec2> robot_start;    // default: the middle of the side y = 0
  // robot.reach of a mobile robot [m]; it draws nothing, so the arrangements are those without
  std::optional<double> reach;
  double manipulation_cost = 0.001;   // the papers' MC = 1 unit on a 1000-unit table
  // Centres are kept at least separation * (r_i + r_j) apart and separation * r from the
  // edges, like the public TRLB suite (1.04); 1.0 allows touching.
  double separation = 1.04;
  std::string name;
  // When placement must give up (wall clock, stop flag): 100000 disks at D = 0.6 take minutes
  // of relaxation. Default: no limit.
  Termination termination;
};

// Throws InputError for out-of-range definitions, and when no arrangement could be found
// (density too high for the separation). std::nullopt when def.termination fired first (a
// runtime outcome, like a planner's timed_out); polled at least every 1024 disk placements or
// relaxation pushes, so it returns within milliseconds of the limit.
std::optional<Instance> generateInstanceWithin(const GeneratorDef& def, Rng& rng);
// The same without a way to stop: throws std::logic_error when def.termination fires.
Instance generateInstance(const GeneratorDef& def, Rng& rng);

// One random valid arrangement of disks with the given radii.
Arrangement randomArrangement(const Table& table, const std::vector<double>& radii,
                              double separation, Rng& rng);

}  // namespace rearrange::tabletop
