#pragma once
// Rendered evidence of one executed lattice episode, and the per-cell verdict read back from
// pixels. Like EvidenceRecorder (evidence.h) it is fed pose snapshots only, and writes:
//   start.png    three-quarter view of the start: tray, objects, arm and its cups
//   goal.png     the tray from above: cell numbers, each object labelled, the goal object of
//                every cell as an outline in its colour
//   op_NNN.png   three-quarter view after operation NNN (objects held by the cups visible), named
//                with its step and operation
//   final.png    the final state from above with the per-cell verdict from pixels and the
//                path of the tool over the episode (top-down frames draw it so far)
//   animation.gif (and animation.mp4 when ffmpeg is installed)
//   summary.png  start, goal and final side by side under the verdict
//   replay.html  the interactive 3D replay (replay.h), unless EvidenceDef::replay is false
// The image check renders the final objects as unlit unique colours from a true orthographic
// camera (robot hidden), takes each object's pixel centroid, assigns it to the cell whose
// square holds it, and sets that beside the physics engine's answer.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rearrange/render/evidence.h"
#include "rearrange/render/lattice_view.h"

namespace rearrange::render {

struct LatticeCellImageCheck {
  int cell = 0;
  int found = 0;                   // object seen in the cell, 0 when none
  double position_error_mm = 0;    // its pixel centroid to the cell centre, world mm
  int physics_found = 0;           // what the physics engine says is in the cell
  double disagreement_mm = 0;      // image vs physics position of the found object
  bool agrees = true;              // same object, disagreement within flag_mm
};

struct LatticeImageCheck {
  bool success = false;  // every cell holds its goal object within tolerance, from pixels
  double max_position_error_mm = 0;
  double max_disagreement_mm = 0;
  std::vector<int> flagged;  // cells where image and physics disagree
  double px_per_mm = 1;
  std::vector<LatticeCellImageCheck> cells;
};

// Located objects by pixels -> the cell verdicts (separate from rendering so tests can feed it).
LatticeImageCheck checkCells(const LatticeScene& scene, const std::vector<LocatedObject>& located,
                             const std::vector<Eigen::Vector2d>& physics_xy, double tolerance_mm, double flag_mm);

class LatticeEvidenceRecorder {
 public:
  // The model must outlive the recorder. def.id_px_per_mm is per world millimetre here.
  LatticeEvidenceRecorder(LatticeScene scene, const robots::RobotModel& robot, EvidenceDef def);

  // Labels of the plan's operations for the replay (operationLabels, replay.h).
  void setActionLabels(std::vector<std::string> labels);
  void start(const EvidenceSnapshot& s);
  void frame(const EvidenceSnapshot& s);
  void operation(int index, const EvidenceSnapshot& s);
  // Writes final.png, summary.png, the animation and the replay; physics_xy: the engine's final object centres (world
  // metres) by object - 1.
  LatticeImageCheck finish(const EvidenceSnapshot& s, const std::vector<Eigen::Vector2d>& physics_xy,
                           double tolerance_mm);

  const std::vector<std::string>& written() const { return files_.written(); }
  const Renderer& renderer() const { return renderer_.renderer(); }

 private:
  TabletopFrame frameOf(const EvidenceSnapshot& s, bool with_robot) const;
  Image view(const EvidenceSnapshot& s, const std::string& title) { return view(s, title, path_); }
  // with the path drawn as given (a prefix of path_)
  Image view(const EvidenceSnapshot& s, const std::string& title, const std::vector<Eigen::Vector2d>& path);
  Image topView(const EvidenceSnapshot& s, bool goal_outlines, bool with_path);
  std::vector<LegendEntry> legend() const;

  LatticeScene scene_;
  EvidenceDef def_;
  TabletopRenderer renderer_;
  RobotDrawer robot_;
  LatticeTrayDrawer tray_;
  TextPainter text_;
  StepNames steps_{"operation"};
  EvidenceFiles files_;
  std::unique_ptr<ReplayRecorder> replay_;
  Image start_image_, goal_image_;
  std::vector<Eigen::Vector2d> path_;  // the tool's, so far (world xy)
};

}  // namespace rearrange::render
