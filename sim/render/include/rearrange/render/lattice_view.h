#pragma once
// Pictures of lattice trays, shared by the evidence of `lattice simulate` (lattice_evidence.h)
// and by `rearrange lattice render`, which draws an instance or a plan without physics: the tray
// (floor and walls), one cylinder per object in its colour, the goal object of every cell as a
// ring, cell and object numbers on top views, and a plan's diagram (pick -> place arrows).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/render/text.h"
#include "rearrange/sim/lattice_tool.h"

namespace rearrange::render {

// The tray as the renderer sees it (world metres); the simulation fills it in.
struct LatticeScene {
  int rows = 1, cols = 1;
  double cell = 0.05;
  double object_radius = 0.015, object_height = 0.02;
  std::vector<Eigen::Vector2d> cell_centres;  // by cell - 1
  std::vector<int> goal;                      // goal object of each cell, by cell - 1
  struct Box {
    Eigen::Vector3d centre, size;
  };
  std::vector<Box> walls;
};

// The scene of an instance on a tray (sim::LatticeTray::sized gives the simulation's tray).
LatticeScene latticeScene(const lattice::Instance& instance, const sim::LatticeTray& tray);

// Objects standing on the floor of their start cells: world poses by object - 1.
std::vector<Eigen::Isometry3d> startPoses(const LatticeScene& scene, const lattice::Instance& instance);

// The default three-quarter camera of lattice pictures: low, from the tray's far side.
OrbitView latticeDefaultView();

// Plan arrows run this many cells to the left of the line between the cells' centres.
constexpr double kArrowLane = 0.38;

class LatticeTrayDrawer {
 public:
  explicit LatticeTrayDrawer(Renderer& renderer);  // uploads its meshes there

  // The tray (its floor as the frame's table, its walls) and the objects at these poses.
  TabletopFrame frame(const LatticeScene& scene, const std::vector<Eigen::Isometry3d>& objects) const;
  // An arrow per move of the plan, from the cell an object is picked from to the cell it is put
  // into, drawn above the objects kArrowLane cells to the left of its direction; pale and thin
  // when that cell is not the object's goal.
  // Operations the start arrangement cannot replay draw nothing (the validator names them).
  void addPlanDiagram(const LatticeScene& scene, const lattice::Instance& instance,
                      const std::vector<lattice::Operation>& operations, TabletopFrame& frame) const;
  // A shaded box (walls, the arm's pedestal).
  DrawItem box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, Rgb colour) const;

 private:
  MeshId box_, head_;
};

// Every cell's goal object as a ring in its colour.
void addGoalRings(const LatticeScene& scene, TabletopFrame& frame);

// Cell numbers ("c7") in each cell's corner and object numbers on the objects (object_xy by
// object - 1) of a top view; each left out where it would be too small to read.
void labelLatticeTop(TextPainter& text, Image& top, const Camera& top_down, const LatticeScene& scene,
                     const std::vector<Eigen::Vector2d>& object_xy);

// How `rearrange lattice render` draws (its flags' defaults).
struct LatticePictureDef {
  bool top = true;                          // from above, else the three-quarter camera
  int width = 800, height = 600;            // [px] the top view's height follows the tray...
  bool fitted = false;                      // ...unless fitted into width x height
  OrbitView camera = latticeDefaultView();  // the three-quarter camera
  bool plain = false;                       // the picture alone: no title, legend or labels
  std::string title;                        // of the instance; the plan's summary follows it
  GlBackend gl = GlBackend::kAuto;          // --gl: the GL back end (gl_context.h)
};

// At most this many cells are drawn (each is a draw call), at least this many pixels per cell.
constexpr int kMaxDrawnCells = 40000;
constexpr double kMinPixelsPerCell = 4;

struct LatticePicture {
  Image image;
  bool plan_valid = true;   // the validator's verdict on the plan (true without one)
  std::string plan_reason;  // why not
};

// The start arrangement with goal rings and, with a plan, its diagram; a title, a legend (moves
// per object) and labels unless def.plain. Throws InputError naming the field for sizes beyond
// image_limits.h (--width/--height) or a lattice too large to draw (instance).
LatticePicture renderLattice(const lattice::Instance& instance, const lattice::Plan* plan,
                             const LatticePictureDef& def);

}  // namespace rearrange::render
