#pragma once
// The interactive 3D replay of one episode: replay.html, one self-contained page that works
// offline. It embeds Debian's three.js (libjs-three, revision 111) and the recorded world poses
// of every body (each object, each robot link with its visual meshes or primitives) at the
// animation's frame rate, quantised to 16-bit integers and base64-encoded typed arrays, with the
// scene (table or tray, goal outlines), the label of each action and the result (each object's
// goal error, the verdict). The page plays, pauses, scrubs, orbits and zooms; its URL fragment
// seeks (#t=3.2), picks the view (view=top) and the ID mode (mode=id: each object unlit in
// replayIdColour, nothing else, no controls), and it publishes its status as JSON in the
// element #replay-status and window.replayStatus (docs/formats.md: the replay page).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "rearrange/render/image.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/robots/model.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::render {

struct EvidenceSnapshot;

// Where Debian's libjs-three puts three.js.
std::string threeJsPath();
// Throws InputError naming --render (and --no-replay) when three.js is not installed.
void requireThreeJs();

struct ReplayScene {
  double table_width = 1, table_height = 1;  // world metres; the top at z = 0 spans [0, w] x [0, h]
  Rgb table_colour{222, 206, 178};
  struct Box {
    Eigen::Vector3d centre, size;
    Rgb colour;
  };
  std::vector<Box> boxes;  // static boxes: tray walls, a stationary arm's pedestal
  struct Object {
    std::string label;  // "3" (tabletop object id, lattice object number)
    double radius = 0.05, height = 0.04;
    Rgb colour;
  };
  std::vector<Object> objects;  // by snapshot disk index
  struct Goal {
    Eigen::Vector2d centre;
    double radius = 0.05;
    Rgb colour;
  };
  std::vector<Goal> goals;
  OrbitView camera;  // the three-quarter view the page starts in
};

struct ReplayResult {
  bool success = false;
  std::string verdict;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};

// "action 7: pick 3 -> buffer (0.41, 0.66)" (or "-> goal (x, y)") for each action, by plan index.
std::vector<std::string> actionLabels(const tabletop::Instance& instance, const std::vector<tabletop::Action>& actions);
// "operation 2: cell 5, pick 3, place 1" for each operation, by plan index.
std::vector<std::string> operationLabels(const std::vector<lattice::Operation>& operations);

// Exact unlit colour of object `index` in the page's ID mode (background white).
Rgb replayIdColour(std::size_t index);

class ReplayRecorder {
 public:
  // The model must outlive the recorder.
  ReplayRecorder(ReplayScene scene, const robots::RobotModel& robot, double fps);

  // Label of each action or operation, by the index the observer reports.
  void setActionLabels(std::vector<std::string> labels) { labels_ = std::move(labels); }
  // Records the snapshot as the next frame (a frame at an earlier or equal time is ignored).
  void frame(const EvidenceSnapshot& s);
  // The whole page; write() puts it at a path atomically.
  std::string html(const ReplayResult& result) const;
  void write(const std::string& path, const ReplayResult& result) const;

  std::size_t frames() const { return times_.size(); }

 private:
  ReplayScene scene_;
  const robots::RobotModel& robot_;
  double fps_;
  std::vector<std::string> labels_;
  std::vector<float> times_;
  std::vector<int> actions_;
  std::vector<float> poses_;  // per frame, per body (objects, then links): x y z qx qy qz qw
};

}  // namespace rearrange::render
