#pragma once
// The testbed's two robots and where they stand.
//
// Stationary arm: the KUKA KR5 sixx R650 (6 revolute joints with the manufacturer's limits, URDF
// and STL meshes from Debian's dart-doc, vendored in robots/models/kr5 with their BSD-2 licence)
// with a suction cup on its flange. Its reach is about 0.65 m, so the tabletop instance is built
// at a scale: the default world scale 0.4 turns the default 1 m x 1 m table into a 0.4 m x 0.4 m
// table (disks, heights and clearances scale alike; reports convert back to instance units). The
// base stands on a pedestal at the middle of the table's y = 0 side: base axis 5 cm outside the
// edge, base plate 20 cm above the table top, facing +y. Raised this way the shoulder can fold
// down over the near edge (the elbow's upper limit of 0.96 rad otherwise leaves a dead zone in
// front of the base) and still stretch to the far corners: every point of the default table is
// reachable with the cup pointing straight down at every height the executor uses, checked on
// a 1 cm grid by robots_kinematics_test.
//
// Mobile manipulator: the same arm and cup on a base that drives on a path around the table at
// a fixed clearance (virtual planar joints x, y, yaw drive it, so one btMultiBody holds base and
// arm). It stops at the perimeter point closest to each pick and place (the planner's mobile
// cost model) with the arm facing the table.
#include <string>
#include <vector>

#include "rearrange/robots/model.h"

namespace rearrange::robots {

// Folder of the vendored models (robots/models in the sources, share/rearrange/robots when
// installed), found at run time (data_directory.h).
std::string modelDirectory();

struct SuctionCup {
  double radius = 0.010;  // [m]
  double length = 0.050;  // [m] from the flange to the tip (the tool point)
};

// KR5 sixx R650 from base_link to palm, plus the cup. Tool z axis = palm x axis (out of the
// flange). Joints: shoulder_yaw, shoulder_pitch, elbow_pitch, elbow_roll, wrist_pitch, wrist_roll.
RobotModel kr5Arm(const SuctionCup& cup = {});

// IK starts for the KR5 with the cup pointing down towards a target seen at `yaw` from the
// shoulder axis: canonical elbow-up postures, deterministic.
std::vector<VectorXd> kr5IkStarts(double yaw);
// A resting posture (tool down, forearm folded) facing `yaw`.
VectorXd kr5Home(double yaw);

// Stationary arm placement relative to the table (world frame = table frame, z up, table top at
// z = 0).
struct StationaryMount {
  double standoff = 0.05;  // [m] base axis outside the y = 0 edge
  double height = 0.20;    // [m] base plate above the table top
};
Isometry3d stationaryBasePose(double table_width, const StationaryMount& mount = {});

struct MobileBaseDef {
  double clearance = 0.09;     // [m] base centre to the table edge, along the outward normal
  double half_width = 0.07;    // [m] base footprint half extent
  double body_height = 0.40;   // [m] base box height, its top is the arm's mount
  double mount_height = 0.20;  // [m] arm base plate above the table top
  double mass = 20.0;          // [kg]
  double max_speed = 0.30;     // [m/s] along x and y
  double max_yaw_rate = 1.5;   // [rad/s]
};

// Joints: base_x, base_y (prismatic), base_yaw (revolute, unlimited), then the KR5's six.
// The root is the world; base_yaw = 0 faces +x.
RobotModel mobileManipulator(const MobileBaseDef& base = {}, const SuctionCup& cup = {});
inline constexpr int kMobileBaseJoints = 3;

}  // namespace rearrange::robots
