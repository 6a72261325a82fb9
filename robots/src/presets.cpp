#include "rearrange/robots/presets.h"

#include <cmath>

#include "rearrange/robots/data_directory.h"
#include "rearrange/robots/urdf.h"

namespace rearrange::robots {
namespace {

Isometry3d translation(double x, double y, double z) {
  Isometry3d t = Isometry3d::Identity();
  t.translation() = Vector3d(x, y, z);
  return t;
}

Link virtualLink(const std::string& name) {
  // Featherstone needs positive mass and inertia on every moving link
  Link l;
  l.name = name;
  l.inertial.mass = 0.1;
  l.inertial.inertia = Eigen::Matrix3d::Identity() * 1e-3;
  return l;
}

}  // namespace

std::string modelDirectory() { return dataDirectory() + "/robots"; }

RobotModel kr5Arm(const SuctionCup& cup) {
  RobotModel m = loadUrdf(modelDirectory() + "/kr5/kr5_sixx_r650.urdf", "base_link", "palm");
  m.name = "kr5_sixx_r650";
  // the flange face is at palm x = 0.028 (palm.STL bounds); the cup continues along palm x
  constexpr double kFlange = 0.028;
  Geometry g;
  g.kind = GeometryKind::kCylinder;
  g.radius = cup.radius;
  g.length = cup.length;
  g.origin = translation(kFlange + cup.length / 2, 0, 0);
  g.origin.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
  g.rgba = Eigen::Vector4d(0.15, 0.15, 0.15, 1.0);
  Link& palm = m.links.back();
  palm.visuals.push_back(g);
  palm.collisions.push_back(g);
  Inertial cup_inertial;
  cup_inertial.mass = 0.05;
  cup_inertial.com = g.origin.translation();
  cup_inertial.inertia = Eigen::Matrix3d::Identity() * 1e-5;
  palm.inertial = combineInertials(palm.inertial, cup_inertial, Isometry3d::Identity());
  // tool z = palm x
  m.tool = translation(kFlange + cup.length, 0, 0);
  m.tool.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
  for (Joint& j : m.joints) {
    // the URDF gives effort 0 (unknown); KR5 axis torques are of this order
    if (j.max_effort <= 0) j.max_effort = 150.0;
  }
  return m;
}

std::vector<VectorXd> kr5IkStarts(double yaw) {
  // shoulder pitch and elbow pitch pairs; the wrist pitch makes the cup point down
  // (the cup points down when shoulder + elbow + wrist pitch = pi/2, rolls at 0)
  const double pairs[][2] = {{0.3, 0.6}, {0.9, 0.0}, {-0.3, 0.9}, {0.6, -0.6}, {1.2, -0.8}, {0.0, 0.3}};
  std::vector<VectorXd> out;
  for (const auto& p : pairs) {
    VectorXd q(6);
    q << yaw, p[0], p[1], 0.0, M_PI / 2 - p[0] - p[1], 0.0;
    out.push_back(q);
  }
  return out;
}

VectorXd kr5Home(double yaw) { return kr5IkStarts(yaw).front(); }

Isometry3d stationaryBasePose(double table_width, const StationaryMount& mount) {
  Isometry3d pose = translation(table_width / 2, -mount.standoff, mount.height);
  pose.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

RobotModel mobileManipulator(const MobileBaseDef& base, const SuctionCup& cup) {
  RobotModel m;
  m.name = "mobile_kr5";
  Link world;
  world.name = "world";
  m.links.push_back(world);

  Joint x;
  x.name = "base_x";
  x.type = JointType::kPrismatic;
  x.axis = Vector3d::UnitX();
  x.limited = false;
  x.max_velocity = base.max_speed;
  x.max_effort = 2000;
  Joint y = x;
  y.name = "base_y";
  y.axis = Vector3d::UnitY();
  Joint yaw;
  yaw.name = "base_yaw";
  yaw.type = JointType::kRevolute;
  yaw.axis = Vector3d::UnitZ();
  yaw.limited = false;
  yaw.max_velocity = base.max_yaw_rate;
  yaw.max_effort = 2000;

  Link body;
  body.name = "mobile_base";
  body.inertial.mass = base.mass;
  const double w = 2 * base.half_width, h = base.body_height;
  body.inertial.com = Vector3d(0, 0, base.mount_height - h / 2);
  body.inertial.inertia = Eigen::Vector3d((w * w + h * h), (w * w + h * h), 2 * w * w).asDiagonal();
  body.inertial.inertia *= base.mass / 12.0;
  Geometry box;
  box.kind = GeometryKind::kBox;
  box.box_size = Vector3d(w, w, h);
  box.origin = translation(0, 0, base.mount_height - h / 2);
  box.rgba = Eigen::Vector4d(0.95, 0.55, 0.1, 1.0);
  body.visuals.push_back(box);
  body.collisions.push_back(box);

  m.joints = {x, y, yaw};
  m.links.push_back(virtualLink("base_x_carriage"));
  m.links.push_back(virtualLink("base_y_carriage"));
  m.links.push_back(body);
  m.append(kr5Arm(cup), translation(0, 0, base.mount_height));
  return m;
}

}  // namespace rearrange::robots
