#include "rearrange/render/camera.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace rearrange::render {
namespace {

Eigen::Matrix4f lookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (target - eye).normalized();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

}  // namespace

Camera Camera::topDown(double x0, double y0, double x1, double y1, int width, int height) {
  if (!(x1 > x0 && y1 > y0 && width > 0 && height > 0)) throw std::invalid_argument("Camera::topDown: empty view");
  Camera c;
  c.width = width;
  c.height = height;
  c.orthographic = true;
  c.x0 = x0;
  c.y0 = y0;
  c.x1 = x1;
  c.y1 = y1;
  const float cx = static_cast<float>((x0 + x1) / 2), cy = static_cast<float>((y0 + y1) / 2);
  c.eye = Eigen::Vector3f(cx, cy, 10.0f);
  c.view = lookAt(c.eye, Eigen::Vector3f(cx, cy, 0), Eigen::Vector3f(0, 1, 0));
  const float hw = static_cast<float>((x1 - x0) / 2), hh = static_cast<float>((y1 - y0) / 2);
  const float n = 0.1f, f = 20.0f;
  Eigen::Matrix4f p = Eigen::Matrix4f::Identity();
  p(0, 0) = 1.0f / hw;
  p(1, 1) = 1.0f / hh;
  p(2, 2) = -2.0f / (f - n);
  p(2, 3) = -(f + n) / (f - n);
  c.projection = p;
  c.keepUnprojection();
  return c;
}

Camera Camera::obliqueOrthographic(const Eigen::Vector3f& target, double azimuth_deg, double elevation_deg,
                                   double half_width, double half_height, int width, int height) {
  Camera c;
  c.width = width;
  c.height = height;
  const double a = azimuth_deg * M_PI / 180, e = elevation_deg * M_PI / 180;
  const Eigen::Vector3f dir(static_cast<float>(std::cos(e) * std::cos(a)), static_cast<float>(std::cos(e) * std::sin(a)),
                            static_cast<float>(std::sin(e)));
  c.eye = target + 10.0f * dir;
  c.view = lookAt(c.eye, target, Eigen::Vector3f(0, 0, 1));
  const float n = 0.1f, f = 20.0f;
  Eigen::Matrix4f p = Eigen::Matrix4f::Identity();
  p(0, 0) = static_cast<float>(1.0 / half_width);
  p(1, 1) = static_cast<float>(1.0 / half_height);
  p(2, 2) = -2.0f / (f - n);
  p(2, 3) = -(f + n) / (f - n);
  c.projection = p;
  c.keepUnprojection();
  return c;
}

void Camera::keepUnprojection() {
  unprojection_ = {view, projection, (projection.cast<double>() * view.cast<double>()).inverse()};
}

Eigen::Matrix4d Camera::inverseViewProjection() const {
  if (view == unprojection_.view && projection == unprojection_.projection) return unprojection_.inverse;
  return (projection.cast<double>() * view.cast<double>()).inverse();
}

Eigen::Vector3d Camera::unproject(double col, double row, double plane_z) const {
  const Eigen::Matrix4d inv = inverseViewProjection();
  const double x = 2 * col / width - 1, y = 1 - 2 * row / height;
  const auto at = [&](double z) {
    const Eigen::Vector4d h = inv * Eigen::Vector4d(x, y, z, 1);
    return Eigen::Vector3d(h.head<3>() / h.w());
  };
  const Eigen::Vector3d a = at(-1), b = at(1);
  const double t = (plane_z - a.z()) / (b.z() - a.z());
  return a + t * (b - a);
}

Camera Camera::perspective(const Eigen::Vector3f& eye, const Eigen::Vector3f& target, float fov_y_deg, int width,
                           int height) {
  Camera c;
  c.width = width;
  c.height = height;
  c.eye = eye;
  c.view = lookAt(eye, target, Eigen::Vector3f(0, 0, 1));
  const float aspect = static_cast<float>(width) / height;
  const float t = std::tan(fov_y_deg * 3.14159265f / 360.0f);
  const float n = 0.05f, f = 30.0f;
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = 1.0f / (aspect * t);
  p(1, 1) = 1.0f / t;
  p(2, 2) = -(f + n) / (f - n);
  p(2, 3) = -2.0f * f * n / (f - n);
  p(3, 2) = -1.0f;
  c.projection = p;
  c.keepUnprojection();
  return c;
}

}  // namespace rearrange::render
