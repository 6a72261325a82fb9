#pragma once
// Draws a robot model: every visual of every link (meshes loaded once through robots/, boxes,
// cylinders and spheres as primitives), placed by the link poses of the moment.
#include <vector>

#include <Eigen/Geometry>

#include "rearrange/render/renderer.h"
#include "rearrange/robots/model.h"

namespace rearrange::render {

class RobotDrawer {
 public:
  // Uploads the model's visual geometry to the renderer; the model must outlive the drawer.
  RobotDrawer(Renderer& renderer, const robots::RobotModel& model);

  // Draw items for link world poses (robots::RobotModel::linkPoses), in the world frame the
  // renderer's camera sees.
  std::vector<DrawItem> items(const std::vector<Eigen::Isometry3d>& link_poses) const;

 private:
  struct Part {
    std::size_t link;
    MeshId mesh;
    Eigen::Isometry3d origin;  // in the link frame
    Eigen::Vector3d scale;     // primitive size (unit meshes)
    Rgb colour;
  };
  std::vector<Part> parts_;
};

}  // namespace rearrange::render
