#include "rearrange/sim/lattice_tool.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rearrange/robots/presets.h"

namespace rearrange::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

Isometry3d translation(const Vector3d& t) {
  Isometry3d out = Isometry3d::Identity();
  out.translation() = t;
  return out;
}

// Cup j's axis in the plate plane (tool x, y).
Vector3d ringPoint(const CupToolDef& tool, int cup) {
  const double a = 2 * M_PI * cup / tool.cups;
  return Vector3d(tool.ring_radius * std::cos(a), tool.ring_radius * std::sin(a), 0);
}

// The arm with the plate as its "cup": the tool point is the plate's underside centre.
robots::RobotModel plateArm(const CupToolDef& tool) {
  robots::SuctionCup plate;
  plate.radius = tool.ring_radius + tool.cup_radius + 0.004;
  plate.length = tool.plate_thickness;
  return robots::kr5Arm(plate);
}

}  // namespace

LatticeTray LatticeTray::sized(int rows, int cols, double cell_size) {
  LatticeTray t;
  t.rows = rows;
  t.cols = cols;
  t.cell = cell_size > 0 ? cell_size : std::min(0.05, 0.4 / std::max(rows, cols));
  t.object_radius = 0.3 * t.cell;
  t.object_height = 0.4 * t.cell;
  t.wall_height = 0.12 * t.cell;
  t.wall_thickness = 0.04 * t.cell;
  return t;
}

Vector2d LatticeTray::cellCentre(int c) const {
  const int r = (c - 1) / cols, k = (c - 1) % cols;
  return Vector2d((k + 0.5) * cell, (rows - r - 0.5) * cell);
}

int LatticeTray::cellAt(const Vector2d& p) const {
  const double col = std::floor(p.x() / cell), row_from_near = std::floor(p.y() / cell);
  if (!(col >= 0 && col < cols && row_from_near >= 0 && row_from_near < rows)) return 0;
  const int r = rows - 1 - static_cast<int>(row_from_near);
  return r * cols + static_cast<int>(col) + 1;
}

std::vector<StaticBox> LatticeTray::walls() const {
  std::vector<StaticBox> out;
  const double z = wall_height / 2;
  // lines x = i * cell (i = 0..cols) run along y, lines y = j * cell along x
  for (int i = 0; i <= cols; ++i)
    out.push_back({Vector3d(i * cell, depth() / 2, z), Vector3d(wall_thickness, depth() + wall_thickness, wall_height)});
  for (int j = 0; j <= rows; ++j)
    out.push_back({Vector3d(width() / 2, j * cell, z), Vector3d(width() + wall_thickness, wall_thickness, wall_height)});
  return out;
}

CupToolDef CupToolDef::forTray(const LatticeTray& tray, int buffers) {
  CupToolDef t;
  t.cups = buffers + 1;
  // neighbouring cup axes a chord 2 R sin(pi / cups) apart
  const double spacing = 2 * tray.object_radius + 0.1 * tray.cell;
  t.ring_radius = spacing / (2 * std::sin(M_PI / t.cups));
  t.cup_radius = 0.4 * tray.object_radius;
  t.cup_length = 0.6 * tray.cell;
  t.stroke = tray.object_height + 0.3 * tray.cell;
  t.plate_thickness = 0.2 * tray.cell;
  return t;
}

robots::RobotModel latticeArm(const CupToolDef& tool) {
  robots::RobotModel m = plateArm(tool);
  m.name = "kr5_sixx_r650_" + std::to_string(tool.cups) + "_cups";
  // cup j's link frame: on the plate's underside at its ring point, axes of the tool frame
  Vector3d previous = Vector3d::Zero();
  for (int j = 0; j < tool.cups; ++j) {
    robots::Joint joint;
    joint.name = "cup" + std::to_string(j) + "_stroke";
    joint.type = robots::JointType::kPrismatic;
    joint.axis = Vector3d::UnitZ();  // out of the plate
    const Vector3d here = ringPoint(tool, j);
    joint.origin = j == 0 ? m.tool * translation(here) : translation(here - previous);
    previous = here;
    // chained: each joint carries the difference to the previous cup's stroke
    joint.lower = -tool.stroke;
    joint.upper = tool.stroke;
    joint.max_velocity = tool.cup_max_speed;
    joint.max_effort = tool.cup_max_force;
    robots::Link link;
    link.name = "cup" + std::to_string(j);
    robots::Geometry g;
    g.kind = robots::GeometryKind::kCylinder;
    g.radius = tool.cup_radius;
    g.length = tool.cup_length;
    g.origin = translation(Vector3d(0, 0, tool.cup_length / 2));
    g.rgba = Eigen::Vector4d(0.15, 0.15, 0.15, 1.0);
    link.collisions.push_back(g);
    // drawn as a rod through the plate, as long as the stroke above it
    robots::Geometry rod = g;
    rod.length = tool.cup_length + tool.stroke;
    rod.origin = translation(Vector3d(0, 0, (tool.cup_length - tool.stroke) / 2));
    link.visuals.push_back(rod);
    link.inertial.mass = 0.05;
    link.inertial.com = Vector3d(0, 0, tool.cup_length / 2);
    link.inertial.inertia = Eigen::Matrix3d::Identity() * 1e-5;
    m.joints.push_back(joint);
    m.links.push_back(link);
  }
  m.tool = translation(Vector3d(0, 0, tool.cup_length));  // the last cup's tip
  return m;
}

robots::RobotModel cupIkModel(const CupToolDef& tool, int cup) {
  robots::RobotModel m = plateArm(tool);
  m.tool = m.tool * translation(ringPoint(tool, cup) + Vector3d(0, 0, tool.cup_length));
  return m;
}

Eigen::VectorXd cupJointTargets(const Eigen::VectorXd& strokes) {
  Eigen::VectorXd q = strokes;
  for (Eigen::Index j = 1; j < q.size(); ++j) q[j] = strokes[j] - strokes[j - 1];
  return q;
}

Eigen::VectorXd cupStrokes(const Eigen::VectorXd& cup_joints) {
  Eigen::VectorXd s = cup_joints;
  for (Eigen::Index j = 1; j < s.size(); ++j) s[j] = s[j - 1] + cup_joints[j];
  return s;
}

robots::Rig latticeRig(const CupToolDef& tool, double tray_width, const robots::StationaryMount& mount) {
  robots::Rig r;
  r.model = latticeArm(tool);
  r.base = robots::stationaryBasePose(tray_width, mount);
  r.home = Eigen::VectorXd::Zero(r.model.dof());
  r.home.head(kArmJoints) = robots::kr5Home(0.0);
  r.first_arm_joint = 0;
  r.arm_joints = kArmJoints;
  r.tool_link = cupLink(0);
  r.arm_ik_starts = robots::kr5IkStarts;
  return r;
}

}  // namespace rearrange::sim
