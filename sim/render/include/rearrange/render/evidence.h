#pragma once
// Rendered evidence of one executed episode, and the verdict read back from pixels.
// The recorder is fed snapshots (poses only, so it knows nothing of the physics engine) and
// writes into one directory:
//   start.png      three-quarter view of the start with the table from above beside it (robot
//                  hidden, so nothing hides the table; evidence_files.h), or top-down alone
//                  (EvidenceDef::top_frames)
//   goal.png       top-down view of the start with the goal outlines
//   place_NNN.png  the same view after action NNN released its object
//   final.png      top-down view of the final state, goal outlines, per-object goal error, and
//                  the path of the tool (stationary arm) or base (mobile) over the episode,
//                  framed to show all of it; top-down frames (EvidenceDef::top_frames) draw
//                  that path so far where it crosses their view of the table
//   animation.gif  the whole rollout in the same view as a time-lapse (timelapse.h: at most
//                  20 s and 3 MB unless EvidenceDef::speedup says otherwise), the step counter
//                  and action on every frame (animation.mp4 too, in real time, when ffmpeg is
//                  installed)
//   summary.png    start, goal and final side by side under the verdict
//   replay.html    the interactive 3D replay (replay.h), unless EvidenceDef::replay is false
// At the end it returns the image check of the final state (image_check.h).
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "rearrange/render/annotate.h"
#include "rearrange/render/evidence_files.h"
#include "rearrange/render/image.h"
#include "rearrange/render/image_check.h"
#include "rearrange/render/replay.h"
#include "rearrange/render/robot_view.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/render/text.h"
#include "rearrange/robots/model.h"
#include "rearrange/tabletop/instance.h"

namespace rearrange::render {

struct EvidenceSnapshot {
  double time = 0;                       // [s] simulated
  std::vector<Eigen::Isometry3d> disks;  // world poses of the disk centres, by instance index
  std::vector<Eigen::Isometry3d> links;  // world poses of the robot's link frames
  // stationary arm: the centre of its base plate, drawn standing on a pedestal down to the floor
  std::optional<Eigen::Vector3d> pedestal_top;
  int action = -1;  // the plan index being executed (the observer's), -1 outside actions
  // the point whose path the top views draw (world): the tool centre point of a stationary arm,
  // the base's centre (on the floor) of a mobile one
  std::optional<Eigen::Vector3d> path_point;
};

// Names the steps of an episode on its frames: each new action index the observer reports is the
// next step, so re-grasps and re-plans count. name(): "step 12 - action 3: pick 5 -> goal (0.41,
// 0.66)" with the plan's labels (actionLabels or operationLabels, replay.h), else "step 12 -
// action 3"; "start" before the first action, "after step 12" between and after actions.
class StepNames {
 public:
  explicit StepNames(std::string unit) : unit_(std::move(unit)) {}
  void setLabels(std::vector<std::string> labels) { labels_ = std::move(labels); }
  std::string name(int action);
  int steps() const { return steps_; }

 private:
  std::string unit_;
  std::vector<std::string> labels_;
  int steps_ = 0, action_ = -1;
};

struct EvidenceDef {
  std::string directory;
  int width = 640;            // three-quarter frames and the animation
  int height = 480;
  int top_width = 800;        // top-down images
  double fps = 10;            // animation frames per simulated second
  double speedup = 0;         // --speedup: simulated seconds per GIF second; 0: at most 20 s
  double id_px_per_mm = 1.0;  // ID render: pixels per instance millimetre (>= 1)
  double flag_mm = 1.0;       // image vs physics disagreement that is flagged
  OrbitView camera;           // the three-quarter camera
  bool top_frames = false;    // start, place and animation frames from above (width wide) instead
  bool replay = true;         // also record and write replay.html (replay.h)
  GlBackend gl = GlBackend::kAuto;  // --gl: the GL back end (gl_context.h)
};

class EvidenceRecorder {
 public:
  // world_scale: world metres per instance unit; disk_height in world metres. The model must
  // outlive the recorder.
  EvidenceRecorder(const tabletop::Instance& instance, double world_scale, double disk_height,
                   const robots::RobotModel& robot, EvidenceDef def);

  // Labels of the plan's actions for the replay (actionLabels, replay.h).
  void setActionLabels(std::vector<std::string> labels);
  void start(const EvidenceSnapshot& s);
  void frame(const EvidenceSnapshot& s);
  void placed(int action, const EvidenceSnapshot& s);
  // Writes final.png, summary.png, the animation and the replay; returns the image check.
  // physics_xy: the engine's final positions in instance units, by index.
  ImageCheck finish(const EvidenceSnapshot& s, const std::vector<Eigen::Vector2d>& physics_xy, double tolerance_mm);

  const std::vector<std::string>& written() const { return files_.written(); }
  const Renderer& renderer() const { return renderer_.renderer(); }

 private:
  TabletopFrame frameOf(const EvidenceSnapshot& s, bool with_goals, bool with_robot) const;
  Image frameView(const EvidenceSnapshot& s, const std::string& title) { return frameView(s, title, path_); }
  // with the path drawn as given (a prefix of path_)
  Image frameView(const EvidenceSnapshot& s, const std::string& title, const std::vector<Eigen::Vector2d>& path);
  std::vector<LegendEntry> legend(const std::vector<std::string>& extra = {}) const;

  const tabletop::Instance& instance_;
  double scale_, disk_height_;
  EvidenceDef def_;
  TabletopRenderer renderer_;
  RobotDrawer robot_;
  MeshId pedestal_;
  TextPainter text_;
  StepNames steps_{"action"};
  EvidenceFiles files_;
  std::unique_ptr<ReplayRecorder> replay_;
  Image start_image_, goal_image_;
  std::vector<Eigen::Vector2d> path_;  // the path point's, so far (world xy)
  bool base_path_ = false;             // the path is the base's (mobile), not the tool's
};

// The path's colour, and its width in an image: 2.7 pixels on an 800-pixel image, wider on
// larger ones.
constexpr Rgb kPathColour{25, 25, 25};
inline double pathThickness(const Image& img) { return std::max(2.5, img.width / 300.0); }
// The margin of a top-down view (topDownCamera's: a fraction of the table's larger side) that
// shows the whole path as well as the table: 0.04 beyond the farthest point off the table.
double pathMargin(const tabletop::Table& table, const std::vector<Eigen::Vector2d>& path);
// An evidence frame, `title` along its top: with def.top_frames the scene from above with the
// path; otherwise its three-quarter view with the table from above beside it, drawn from
// `unhidden` (the scene without the robot, so nothing hides the table) with the path.
Image evidenceFrame(TabletopRenderer& renderer, TextPainter& text, const EvidenceDef& def,
                    const TabletopFrame& scene, const TabletopFrame& unhidden,
                    const std::vector<Eigen::Vector2d>& path, const std::string& title);
// Appends the snapshot's path point unless it is within 1 mm of the last one.
void extendPath(std::vector<Eigen::Vector2d>& path, const EvidenceSnapshot& s);

}  // namespace rearrange::render
