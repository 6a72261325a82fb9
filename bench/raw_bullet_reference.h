#pragma once
// The reference for sim_bench's real-time factor: the same table and disks as an episode (world
// scale, disk size, density, friction, sleeping thresholds, solver and step as sim::World),
// without the robot, stepped as many times as the episode was: what Bullet alone costs.
#include "rearrange/tabletop/instance.h"

namespace rearrange::bench_support {

// Wall seconds of `steps` steps of the scene at the instance's start arrangement.
double rawBulletSeconds(const tabletop::Instance& instance, double world_scale, long steps);

}  // namespace rearrange::bench_support
