#pragma once
// The k-buffer end effector of the lattice executor and the tray it works on.
//
// Tool: a round plate on the KR5's flange with cups = k + 1 suction cups in a ring under it,
// parallel to the flange axis. k cups are the buffers; the extra one is the swap slot that a
// pick-n-swap needs while it holds k objects: it lifts the stored object before it puts the held
// one down. Each cup slides out of the plate on its own prismatic stroke joint, so one cup is
// lowered into a cell while the objects on the other cups stay above the neighbouring objects.
//
// The btMultiBody of sim/world.h is a serial chain, so the cup joints are chained: cup j's
// link hangs from cup j-1's (all strokes along the same tool axis), and cup j's own stroke is
// the sum of the chained joint values 0..j. cupJointTargets() turns strokes into joint values.
//
// Tray: rows x cols square cells of side `cell` (world metres) on a floor whose top is z = 0,
// low walls between the cells and around them; cell 1 (row 0, col 0) at the far left as seen
// by the arm, which stands at the middle of the y = 0 side as the tabletop's stationary arm does.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rearrange/robots/model.h"
#include "rearrange/robots/presets.h"
#include "rearrange/robots/rig.h"
#include "rearrange/sim/world.h"

namespace rearrange::sim {

struct LatticeTray {
  int rows = 1, cols = 1;
  double cell = 0.05;            // [m] cell side
  double object_radius = 0.015;  // [m] cylinders, one per cell
  double object_height = 0.02;   // [m]
  double wall_height = 0.006;    // [m]
  double wall_thickness = 0.002; // [m]

  // Sizes from the instance: cells of min(0.05, 0.4 / max(rows, cols)) m (so the tray fits the
  // KR5's reach like the default tabletop), or of `cell_size` when positive; objects 0.3 of
  // the cell in radius and 0.4 in height, walls 0.12 high.
  static LatticeTray sized(int rows, int cols, double cell_size = 0);

  double width() const { return cols * cell; }   // x extent
  double depth() const { return rows * cell; }   // y extent
  // Centre of cell c (1..rows*cols, row-major) on the floor plane.
  Eigen::Vector2d cellCentre(int c) const;
  // The cell whose square holds point p, or 0 outside the tray.
  int cellAt(const Eigen::Vector2d& p) const;
  // Walls between the cells and around the tray.
  std::vector<StaticBox> walls() const;
};

struct CupToolDef {
  int cups = 2;                // k + 1
  double ring_radius = 0.02;   // [m] cup axes from the flange axis
  double cup_radius = 0.006;   // [m]
  double cup_length = 0.03;    // [m] retracted: plate bottom to cup tip
  double stroke = 0.035;       // [m] how far a cup slides out
  double plate_thickness = 0.01;
  double cup_max_speed = 0.2;  // [m/s] of a stroke joint
  double cup_max_force = 200;  // [N]

  // Cups for k buffers sized to the tray: held objects on neighbouring cups clear each other
  // by a tenth of a cell, and a lowered cup's stroke lifts the others' objects 0.3 cells above
  // the stored ones.
  static CupToolDef forTray(const LatticeTray& tray, int buffers);
};

// KR5 sixx R650 + plate + chained cup joints: joints 0-5 the arm, 6.. the cups.
robots::RobotModel latticeArm(const CupToolDef& tool);
inline constexpr int kArmJoints = 6;
// The model link of cup j (the link whose collider is the cup).
inline int cupLink(int cup) { return kArmJoints + 1 + cup; }

// The arm alone (6 joints) with its tool point at cup j's tip, cup retracted: IK targets it.
robots::RobotModel cupIkModel(const CupToolDef& tool, int cup);

// The lattice robot: latticeArm on the tabletop pedestal at the middle of the tray's y = 0 side,
// resting with the KR5's home posture and every cup retracted; cup 0 is its tool link.
robots::Rig latticeRig(const CupToolDef& tool, double tray_width, const robots::StationaryMount& mount = {});

// Joint values of the cup chain (tool.cups entries) for the given strokes (m, 0 = retracted).
Eigen::VectorXd cupJointTargets(const Eigen::VectorXd& strokes);
// Strokes from the chained joint values.
Eigen::VectorXd cupStrokes(const Eigen::VectorXd& cup_joints);

}  // namespace rearrange::sim
