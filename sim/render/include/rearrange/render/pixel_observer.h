#pragma once
// The robot's eyes in closed-loop execution (sim/closed_loop.h, ObserveMode::kPixels): an
// overhead camera's ID render of the table with the robot in it, drawn as an occluder, and every
// object located from its pixels (TabletopRenderer::observe): its centroid when nothing hides
// it, a circle of its known radius fitted to its visible outline when the arm hides part of it,
// not seen when too little of it shows.
#include "rearrange/render/gl_context.h"
#include "rearrange/sim/closed_loop.h"
#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/instance.h"

namespace rearrange::render {

// world_scale: world metres per instance unit; disk_height in world metres; px_per_mm: ID
// pixels per instance millimetre; gl: the back end (gl_context.h). The renderer is made on the
// first call (so a rollout's forked episode makes its own) and kept for the episode's later calls.
sim::TableObserver pixelObserver(const tabletop::Instance& instance, double world_scale, double disk_height,
                                 double px_per_mm = 1.0, GlBackend gl = GlBackend::kAuto);

// Gives config the pixel observer when its closed loop observes pixels and it has no observer.
void usePixelEyes(sim::SimConfig& config, const tabletop::Instance& instance, double px_per_mm = 1.0,
                  GlBackend gl = GlBackend::kAuto);

}  // namespace rearrange::render
