#pragma once
// What a mobile rig's arm reaches from where its base stands at a table (issue 16): the base
// `clearance` outside a straight table edge, facing in (sim/base_path.h's stop), the tool
// pointing down as the executor's IK puts it (solveToolDown). The reach is a radius about the
// stand, the point of the edge in front of the base: every probe point of the half disc of that
// radius on the table's side, at every probe height, is solved. A table corner's stand reaches a
// quarter of that half disc, so the figure holds at every stand.
#include "rearrange/robots/rig.h"

namespace rearrange::robots {

struct StandReachProbe {
  double clearance = 0.09;  // [m] base centre to the table edge (MobileBaseDef::clearance)
  double z_low = 0.0;       // [m] lowest tool height probed, above the table top
  double z_high = 0.12;  // [m] highest: the carry height at world_scale 0.92 (0.13 instance units)
  int heights = 7;       // probe heights from z_low to z_high, both included
  int angles = 25;       // probe directions over the half disc, both edge directions included
  double step = 0.01;    // [m] between probe radii, from 0 (the stand itself)
  double max_radius = 1.5;  // [m] the probe stops here
};

// The largest probe radius r such that every probe point within r of the stand is solved
// (0 when the stand itself is not; max_radius when every probe is).
double measureStandReach(const Rig& mobile_rig, const StandReachProbe& probe = {});

// The mobile KR5 rig's (mobileKr5Rig with its defaults) verified reach from a stand [m]:
// measureStandReach finds 0.39 m with the default probe (tool heights 0 to 0.12 m; bench/
// stand_reach prints it, tests/robots_kinematics_test checks it). The margin of 0.09 m is what
// execution needed: on 2 x 1 tables with reach 0.6 (D = 0.25, seeds 1-3, STRAP + stands and
// mobile-reach), scaled to 0.35 m 2 of 18 executed plans with n = 9 and 11 dropped a held
// object, none at 0.32 or 0.30 m (docs/results.md).
// Valid while the carry height stays within the probe: world_scale <= 0.92 with the executor's
// default disk height and clearance, i.e. robot.reach >= 0.33.
inline constexpr double kMobileKr5StandReach = 0.30;

}  // namespace rearrange::robots
