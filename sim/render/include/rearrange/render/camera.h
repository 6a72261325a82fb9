#pragma once
// Cameras: a true orthographic top-down view of a rectangle of the table plane (verification
// and plan diagrams) and a perspective view (the three-quarter view that shows the robot).
// World frame: the table frame (x, y in metres) with the table top at z = 0, z up.
#include <Eigen/Core>

namespace rearrange::render {

struct Camera {
  int width = 640;
  int height = 480;
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();
  Eigen::Vector3f eye = Eigen::Vector3f::Zero();
  // top-down only: the rectangle seen, x0 <= x <= x1, y0 <= y <= y1
  bool orthographic = false;
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;

  // Looks straight down at [x0, x1] x [y0, y1]; the pixel grid must have the rectangle's aspect
  // (pixels are square to within one pixel).
  static Camera topDown(double x0, double y0, double x1, double y1, int width, int height);
  // Parallel projection along a slanted direction: from azimuth (about z, from +x) and elevation
  // (above the table plane) at target, seeing half_width x half_height metres of the image plane.
  static Camera obliqueOrthographic(const Eigen::Vector3f& target, double azimuth_deg, double elevation_deg,
                                    double half_width, double half_height, int width, int height);
  // Looks from eye at target, vertical field of view in degrees.
  static Camera perspective(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, float fov_y_deg,
                            int width, int height);

  // Top-down: table-plane point of a (fractional) pixel position; (0, 0) is the top-left corner
  // of the top-left pixel.
  Eigen::Vector2d pixelToTable(double col, double row) const {
    return {x0 + col * (x1 - x0) / width, y1 - row * (y1 - y0) / height};
  }
  // Any camera: the point at height plane_z seen at a (fractional) pixel position. The inverse of
  // P * V is kept from the factories (see unprojection) and used while view and projection are
  // the ones it was made from; a camera whose matrices were changed since inverts them per call.
  Eigen::Vector3d unproject(double col, double row, double plane_z) const;
  Eigen::Vector2d tableToPixel(double x, double y) const {
    return {(x - x0) * width / (x1 - x0), (y1 - y) * height / (y1 - y0)};
  }

 private:
  // The inverse of projection * view (in double) and the matrices it inverts.
  struct Unprojection {
    Eigen::Matrix4f view, projection;
    Eigen::Matrix4d inverse;
  };
  void keepUnprojection();
  Eigen::Matrix4d inverseViewProjection() const;
  Unprojection unprojection_{Eigen::Matrix4f::Zero(), Eigen::Matrix4f::Zero(), Eigen::Matrix4d::Zero()};
};

}  // namespace rearrange::render
