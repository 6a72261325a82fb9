#pragma once
// The verdict read back from pixels, independent of the physics state: the final disks are drawn
// as unlit unique colours from a true orthographic camera over the table (robot hidden, no
// dithering, no multisampling), each object's pixel centroid is its position, and that position
// is compared with the goal and with the physics engine's own.
#include <vector>

#include <Eigen/Geometry>

#include "rearrange/render/tabletop_view.h"
#include "rearrange/tabletop/instance.h"

namespace rearrange::render {

struct ImageCheckDef {
  double px_per_mm = 1.0;     // ID render: pixels per instance millimetre (>= 1)
  double tolerance_mm = 5.0;  // success: every object seen and within this of its goal
  double flag_mm = 1.0;       // image vs physics disagreement that is flagged
};

struct ObjectImageCheck {
  int id = 0;
  bool seen = false;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // from pixels, instance units
  double goal_error_mm = 0;
  double disagreement_mm = 0;  // image vs physics
};

struct ImageCheck {
  bool success = false;  // every object seen and within tolerance of its goal
  double max_goal_error_mm = 0;
  double max_disagreement_mm = 0;
  std::vector<int> flagged;  // ids whose disagreement exceeds flag_mm, or not seen
  double px_per_mm = 1;
  std::vector<ObjectImageCheck> objects;
};

// disks: world poses of the disk centres by instance index (world metres, world_scale metres per
// instance unit, disk_height in world metres); physics_xy: the engine's positions in instance
// units, by index.
ImageCheck checkFromPixels(TabletopRenderer& renderer, const tabletop::Instance& instance, double world_scale,
                           double disk_height, const std::vector<Eigen::Isometry3d>& disks,
                           const std::vector<Eigen::Vector2d>& physics_xy, const ImageCheckDef& def = {});

}  // namespace rearrange::render
