#include "rearrange/render/lattice_evidence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "rearrange/common/input_error.h"

namespace rearrange::render {
namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The cell whose square holds p, 0 when none.
int cellOf(const LatticeScene& scene, const Eigen::Vector2d& p) {
  for (std::size_t c = 0; c < scene.cell_centres.size(); ++c) {
    const Eigen::Vector2d d = (p - scene.cell_centres[c]).cwiseAbs();
    if (d.x() < scene.cell / 2 && d.y() < scene.cell / 2) return static_cast<int>(c) + 1;
  }
  return 0;
}

}  // namespace

LatticeImageCheck checkCells(const LatticeScene& scene, const std::vector<LocatedObject>& located,
                             const std::vector<Eigen::Vector2d>& physics_xy, double tolerance_mm, double flag_mm) {
  LatticeImageCheck check;
  const int cells = static_cast<int>(scene.cell_centres.size());
  std::map<int, std::vector<std::size_t>> seen_in, physics_in;
  for (const LocatedObject& o : located)
    if (o.seen) seen_in[cellOf(scene, o.centre)].push_back(o.index);
  for (std::size_t i = 0; i < physics_xy.size(); ++i) physics_in[cellOf(scene, physics_xy[i])].push_back(i);
  check.success = true;
  for (int c = 1; c <= cells; ++c) {
    LatticeCellImageCheck r;
    r.cell = c;
    const auto& here = seen_in[c];
    const auto& there = physics_in[c];
    if (!there.empty()) r.physics_found = static_cast<int>(there.front()) + 1;
    if (!here.empty()) {
      const std::size_t i = here.front();
      r.found = static_cast<int>(i) + 1;
      r.position_error_mm = (located[i].centre - scene.cell_centres[static_cast<std::size_t>(c - 1)]).norm() * 1000;
      if (i < physics_xy.size()) r.disagreement_mm = (located[i].centre - physics_xy[i]).norm() * 1000;
      check.max_position_error_mm = std::max(check.max_position_error_mm, r.position_error_mm);
      check.max_disagreement_mm = std::max(check.max_disagreement_mm, r.disagreement_mm);
    }
    r.agrees = r.found == r.physics_found && here.size() == there.size() && r.disagreement_mm <= flag_mm;
    if (!r.agrees) check.flagged.push_back(c);
    const int goal = c - 1 < static_cast<int>(scene.goal.size()) ? scene.goal[static_cast<std::size_t>(c - 1)] : 0;
    check.success = check.success && here.size() == 1 && r.found == goal && r.position_error_mm <= tolerance_mm;
    check.cells.push_back(r);
  }
  return check;
}

LatticeEvidenceRecorder::LatticeEvidenceRecorder(LatticeScene scene, const robots::RobotModel& robot, EvidenceDef def)
    : scene_(std::move(scene)),
      def_(std::move(def)),
      renderer_(createOffscreenContext(def_.gl)),
      robot_(renderer_.renderer(), robot),
      tray_(renderer_.renderer()),
      files_(def_, tabletop::Table{scene_.cols * scene_.cell, scene_.rows * scene_.cell}, def_.id_px_per_mm) {
  if (!def_.replay) return;
  ReplayScene r;
  r.table_width = scene_.cols * scene_.cell;
  r.table_height = scene_.rows * scene_.cell;
  for (const LatticeScene::Box& w : scene_.walls) r.boxes.push_back({w.centre, w.size, Rgb{176, 150, 116}});
  for (std::size_t i = 0; i < scene_.cell_centres.size(); ++i)
    r.objects.push_back({std::to_string(i + 1), scene_.object_radius, scene_.object_height, objectColour(i)});
  for (std::size_t c = 0; c < scene_.cell_centres.size() && c < scene_.goal.size(); ++c)
    if (scene_.goal[c] > 0)
      r.goals.push_back({scene_.cell_centres[c], scene_.object_radius, objectColour(static_cast<std::size_t>(scene_.goal[c] - 1))});
  r.camera = def_.camera;
  replay_ = std::make_unique<ReplayRecorder>(std::move(r), robot, def_.fps);
}

void LatticeEvidenceRecorder::setActionLabels(std::vector<std::string> labels) {
  steps_.setLabels(labels);
  if (replay_) replay_->setActionLabels(std::move(labels));
}

TabletopFrame LatticeEvidenceRecorder::frameOf(const EvidenceSnapshot& s, bool with_robot) const {
  TabletopFrame f = tray_.frame(scene_, s.disks);
  if (with_robot) {
    const std::vector<DrawItem> arm = robot_.items(s.links);
    f.robot.insert(f.robot.end(), arm.begin(), arm.end());
    if (s.pedestal_top) {
      // a 10 cm square column from the base plate down to 0.6 m below the tray floor
      const Eigen::Vector3d& p = *s.pedestal_top;
      f.robot.push_back(tray_.box(Eigen::Vector3d(p.x(), p.y(), (p.z() - 0.6) / 2), Eigen::Vector3d(0.1, 0.1, p.z() + 0.6),
                                  Rgb{120, 124, 130}));
    }
  }
  return f;
}

std::vector<LegendEntry> LatticeEvidenceRecorder::legend() const {
  std::vector<LegendEntry> out;
  for (std::size_t i = 0; i < scene_.cell_centres.size(); ++i)
    out.push_back({objectColour(i), "object " + std::to_string(i + 1)});
  return out;
}

Image LatticeEvidenceRecorder::view(const EvidenceSnapshot& s, const std::string& title,
                                    const std::vector<Eigen::Vector2d>& path) {
  return evidenceFrame(renderer_, text_, def_, frameOf(s, true), frameOf(s, false), path, title);
}

Image LatticeEvidenceRecorder::topView(const EvidenceSnapshot& s, bool goal_outlines, bool with_path) {
  TabletopFrame f = frameOf(s, false);
  if (goal_outlines) addGoalRings(scene_, f);
  // the final view is wide enough for the whole path (the cups leave the tray)
  const double margin = with_path ? pathMargin(f.table, path_) : 0.04;
  Image top = renderer_.topDown(f, def_.top_width, margin);
  const Camera cam = TabletopRenderer::topDownCamera(f.table, def_.top_width, margin);
  if (with_path) drawPath(top, cam, path_, kPathColour, pathThickness(top));
  std::vector<Eigen::Vector2d> xy;
  for (const Eigen::Isometry3d& p : s.disks) xy.push_back(p.translation().head<2>());
  labelLatticeTop(text_, top, cam, scene_, xy);
  return top;
}

void LatticeEvidenceRecorder::start(const EvidenceSnapshot& s) {
  extendPath(path_, s);
  start_image_ = view(s, "start");
  goal_image_ = topView(s, true, false);
  files_.png("start.png", withLegend(text_, start_image_, "", legend()));
  files_.png("goal.png", withLegend(text_, goal_image_, "start; rings: the object each cell must hold", legend()));
  frame(s);
}

void LatticeEvidenceRecorder::frame(const EvidenceSnapshot& s) {
  extendPath(path_, s);
  if (!files_.frameDue(s.time)) return;
  // the path as it is now: a dropped frame may be drawn at the end, when the path is longer
  const std::size_t points = path_.size();
  files_.offerFrame(s.time, steps_.name(s.action) + "   t = " + fixed(s.time, 1) + " s", [this, s, points] {
    return view(s, "", std::vector<Eigen::Vector2d>(path_.begin(), path_.begin() + static_cast<std::ptrdiff_t>(points)));
  });
  if (replay_) replay_->frame(s);
}

void LatticeEvidenceRecorder::operation(int index, const EvidenceSnapshot& s) {
  char name[32];
  std::snprintf(name, sizeof name, "op_%03d.png", index);
  extendPath(path_, s);
  // objects above the floor hang from the cups
  std::string held;
  for (std::size_t i = 0; i < s.disks.size(); ++i)
    if (s.disks[i].translation().z() > scene_.object_height) held += " " + std::to_string(i + 1);
  files_.png(name, view(s, steps_.name(index) + ", t = " + fixed(s.time, 1) + " s, cups hold:" +
                          (held.empty() ? std::string(" nothing") : held)));
}

LatticeImageCheck LatticeEvidenceRecorder::finish(const EvidenceSnapshot& s, const std::vector<Eigen::Vector2d>& physics_xy,
                                                  double tolerance_mm) {
  const TabletopFrame objects = frameOf(s, false);
  TabletopFrame disks_only;
  disks_only.table = objects.table;
  disks_only.disks = objects.disks;
  const auto located = renderer_.locate(disks_only, s.disks.size(), def_.id_px_per_mm);
  LatticeImageCheck check = checkCells(scene_, located, physics_xy, tolerance_mm, def_.flag_mm);
  check.px_per_mm = def_.id_px_per_mm;
  int correct = 0;
  for (const LatticeCellImageCheck& c : check.cells)
    correct += c.found == scene_.goal[static_cast<std::size_t>(c.cell - 1)] && c.position_error_mm <= tolerance_mm;
  const std::string title = "final (from pixels): " + std::to_string(correct) + " of " +
                            std::to_string(check.cells.size()) + " cells correct, max error " +
                            fixed(check.max_position_error_mm, 2) + " mm" + (check.flagged.empty() ? "" : ", DISAGREES with physics");
  extendPath(path_, s);
  const Image final_top = topView(s, true, true);
  std::vector<LegendEntry> entries = legend();
  entries.push_back({kPathColour, "path of the cups"});
  files_.png("final.png", withLegend(text_, final_top, title, entries));
  const std::string verdict = std::string(check.success ? "SUCCESS" : "FAILURE") + ": " + title.substr(21) + " (from pixels)";
  files_.summary(text_, {{"start", start_image_}, {"goal", goal_image_}, {"final", final_top}}, verdict, check.success);
  frame(s);
  files_.writeAnimation();
  if (replay_) {
    replay_->frame(s);  // the final state, whether or not an animation frame was due
    ReplayResult r;
    r.success = check.success;
    r.verdict = verdict;
    r.columns = {"cell", "goal object", "found (pixels)", "position error, pixels [mm]", "found (physics)"};
    for (const LatticeCellImageCheck& c : check.cells) {
      const int goal = scene_.goal[static_cast<std::size_t>(c.cell - 1)];
      r.rows.push_back({std::to_string(c.cell), goal ? std::to_string(goal) : "-", c.found ? std::to_string(c.found) : "-",
                        c.found ? fixed(c.position_error_mm, 2) : "-", c.physics_found ? std::to_string(c.physics_found) : "-"});
    }
    files_.replay(*replay_, r);
  }
  return check;
}

}  // namespace rearrange::render
