#include "rearrange/render/evidence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "rearrange/common/input_error.h"
#include "rearrange/render/annotate.h"
#include "rearrange/render/timelapse.h"

namespace rearrange::render {
namespace {

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

double pathMargin(const tabletop::Table& table, const std::vector<Eigen::Vector2d>& path) {
  double out = 0;
  for (const Eigen::Vector2d& p : path)
    out = std::max({out, -p.x(), p.x() - table.width, -p.y(), p.y() - table.height});
  return 0.04 + out / std::max(table.width, table.height);
}

void extendPath(std::vector<Eigen::Vector2d>& path, const EvidenceSnapshot& s) {
  if (!s.path_point) return;
  const Eigen::Vector2d p = s.path_point->head<2>();
  if (path.empty() || (p - path.back()).norm() >= 1e-3) path.push_back(p);
}

Image evidenceFrame(TabletopRenderer& renderer, TextPainter& text, const EvidenceDef& def,
                    const TabletopFrame& scene, const TabletopFrame& unhidden,
                    const std::vector<Eigen::Vector2d>& path, const std::string& title) {
  Image img;
  if (def.top_frames) {
    img = renderer.topDown(scene, def.width, 0.04, 1);
    drawPath(img, TabletopRenderer::topDownCamera(scene.table, def.width, 0.04), path, kPathColour, pathThickness(img));
  } else {
    img = renderer.perspective(scene, def.width, def.height, 1, def.camera);
    const int w = besideWidth(def, unhidden.table);
    Image top = renderer.topDownFitted(unhidden, w, def.height, 0.04, 1);
    drawPath(top, TabletopRenderer::topDownFittedCamera(unhidden.table, w, def.height, 0.04), path, kPathColour,
             pathThickness(top));
    img = besideTopView(img, top);
  }
  drawCaption(text, img, title);  // on a light band, so it reads over the robot
  return img;
}

std::string StepNames::name(int action) {
  if (action < 0) return steps_ == 0 ? "start" : "after step " + std::to_string(steps_);
  if (action != action_) {
    ++steps_;
    action_ = action;
  }
  const std::size_t a = static_cast<std::size_t>(action);
  return "step " + std::to_string(steps_) + " - " +
         (a < labels_.size() ? labels_[a] : unit_ + " " + std::to_string(action));
}

EvidenceRecorder::EvidenceRecorder(const tabletop::Instance& instance, double world_scale, double disk_height,
                                   const robots::RobotModel& robot, EvidenceDef def)
    : instance_(instance),
      scale_(world_scale),
      disk_height_(disk_height),
      def_(std::move(def)),
      renderer_(createOffscreenContext(def_.gl)),
      robot_(renderer_.renderer(), robot),
      pedestal_(renderer_.renderer().upload(boxMesh(Eigen::Vector3f(1, 1, 1)))),
      files_(def_, tabletop::Table{instance.table().width * world_scale, instance.table().height * world_scale},
             def_.id_px_per_mm / world_scale) {
  if (!def_.replay) return;
  ReplayScene scene;
  scene.table_width = instance.table().width * world_scale;
  scene.table_height = instance.table().height * world_scale;
  for (std::size_t i = 0; i < instance.size(); ++i) {
    scene.objects.push_back({std::to_string(instance.disk(i).id), instance.radius(i) * world_scale, disk_height, objectColour(i)});
    scene.goals.push_back({instance.disk(i).goal * world_scale, instance.radius(i) * world_scale, objectColour(i)});
  }
  scene.camera = def_.camera;
  replay_ = std::make_unique<ReplayRecorder>(std::move(scene), robot, def_.fps);
}

void EvidenceRecorder::setActionLabels(std::vector<std::string> labels) {
  steps_.setLabels(labels);
  if (replay_) replay_->setActionLabels(std::move(labels));
}

TabletopFrame EvidenceRecorder::frameOf(const EvidenceSnapshot& s, bool with_goals, bool with_robot) const {
  TabletopFrame f;
  f.table = tabletop::Table{instance_.table().width * scale_, instance_.table().height * scale_};
  for (std::size_t i = 0; i < s.disks.size(); ++i) {
    DiskPose d;
    d.index = i;
    d.radius = instance_.radius(i) * scale_;
    d.height = disk_height_;
    d.pose = s.disks[i];
    f.disks.push_back(d);
  }
  if (with_goals)
    for (std::size_t i = 0; i < instance_.size(); ++i)
      f.outlines.push_back({instance_.disk(i).goal * scale_, instance_.radius(i) * scale_, objectColour(i), false});
  if (with_robot) {
    f.robot = robot_.items(s.links);
    if (s.pedestal_top) {
      // a 10 cm square column (world size) from the plate down to 0.6 m below the table top
      const Eigen::Vector3d& p = *s.pedestal_top;
      const double bottom = -0.6, side = 0.10;
      Eigen::Affine3d t = Eigen::Affine3d::Identity();
      t.translate(Eigen::Vector3d(p.x(), p.y(), (p.z() + bottom) / 2));
      t.scale(Eigen::Vector3d(side, side, p.z() - bottom));
      f.robot.push_back({pedestal_, t.matrix().cast<float>(), Rgb{120, 124, 130}, false});
    }
  }
  return f;
}

std::vector<LegendEntry> EvidenceRecorder::legend(const std::vector<std::string>& extra) const {
  std::vector<LegendEntry> out;
  for (std::size_t i = 0; i < instance_.size(); ++i)
    out.push_back({objectColour(i), "object " + std::to_string(instance_.disk(i).id) + (i < extra.size() ? extra[i] : "")});
  return out;
}

Image EvidenceRecorder::frameView(const EvidenceSnapshot& s, const std::string& title,
                                  const std::vector<Eigen::Vector2d>& path) {
  return evidenceFrame(renderer_, text_, def_, frameOf(s, true, true), frameOf(s, true, false), path, title);
}

void EvidenceRecorder::start(const EvidenceSnapshot& s) {
  base_path_ = !s.pedestal_top;
  extendPath(path_, s);
  start_image_ = frameView(s, "start");
  files_.png("start.png", withLegend(text_, start_image_, "", legend()));
  // goal outlines over the start, from above, each labelled with its object
  const TabletopFrame f = frameOf(s, true, false);
  Image top = renderer_.topDown(f, def_.top_width);
  const Camera cam = TabletopRenderer::topDownCamera(f.table, def_.top_width, 0.04);
  const int size = std::max(9, static_cast<int>(cam.width * f.disks.front().radius / (cam.x1 - cam.x0) * 0.7));
  for (std::size_t i = 0; i < instance_.size(); ++i)
    labelAt(text_, top, cam, s.disks[i].translation().head<2>(), std::to_string(instance_.disk(i).id), size);
  goal_image_ = top;
  files_.png("goal.png", withLegend(text_, top, "start with goal outlines", legend()));
  frame(s);
}

void EvidenceRecorder::frame(const EvidenceSnapshot& s) {
  extendPath(path_, s);
  if (!files_.frameDue(s.time)) return;
  // the path as it is now: a dropped frame may be drawn at the end, when the path is longer
  const std::size_t points = path_.size();
  files_.offerFrame(s.time, steps_.name(s.action) + "   t = " + fixed(s.time, 1) + " s", [this, s, points] {
    return frameView(s, "", std::vector<Eigen::Vector2d>(path_.begin(), path_.begin() + static_cast<std::ptrdiff_t>(points)));
  });
  if (replay_) replay_->frame(s);
}

void EvidenceRecorder::placed(int action, const EvidenceSnapshot& s) {
  char name[32];
  std::snprintf(name, sizeof name, "place_%03d.png", action);
  extendPath(path_, s);
  files_.png(name, frameView(s, steps_.name(action) + ", t = " + fixed(s.time, 1) + " s"));
}

ImageCheck EvidenceRecorder::finish(const EvidenceSnapshot& s, const std::vector<Eigen::Vector2d>& physics_xy,
                                    double tolerance_mm) {
  ImageCheckDef check_def;
  check_def.px_per_mm = def_.id_px_per_mm;
  check_def.tolerance_mm = tolerance_mm;
  check_def.flag_mm = def_.flag_mm;
  const ImageCheck check = checkFromPixels(renderer_, instance_, scale_, disk_height_, s.disks, physics_xy, check_def);
  std::vector<std::string> extra;
  for (const ObjectImageCheck& o : check.objects)
    extra.push_back(o.seen ? ": " + fixed(o.goal_error_mm, 2) + " mm" : ": not seen");
  // final state from above with goal outlines and each object's error from pixels
  const TabletopFrame f = frameOf(s, true, false);
  extendPath(path_, s);
  // wide enough for the whole path (a mobile base drives around the table)
  const double margin = pathMargin(f.table, path_);
  Image top = renderer_.topDown(f, def_.top_width, margin);
  const Camera cam = TabletopRenderer::topDownCamera(f.table, def_.top_width, margin);
  const int size = std::max(9, static_cast<int>(cam.width * f.disks.front().radius / (cam.x1 - cam.x0) * 0.55));
  drawPath(top, cam, path_, kPathColour, pathThickness(top));
  for (std::size_t i = 0; i < instance_.size(); ++i)
    labelAt(text_, top, cam, s.disks[i].translation().head<2>(), std::to_string(instance_.disk(i).id), size);
  const std::string title = std::string("final: ") + (check.success ? "all" : "NOT all") + " within " +
                            fixed(tolerance_mm, 1) + " mm (from pixels), max " + fixed(check.max_goal_error_mm, 2) + " mm";
  std::vector<LegendEntry> entries = legend(extra);
  entries.push_back({kPathColour, base_path_ ? "path of the base" : "path of the tool"});
  files_.png("final.png", withLegend(text_, top, title, entries));
  const std::string verdict = std::string(check.success ? "SUCCESS" : "FAILURE") + ": " + title.substr(7);
  files_.summary(text_, {{"start", start_image_}, {"goal", goal_image_}, {"final", top}}, verdict, check.success);
  frame(s);
  files_.writeAnimation();
  if (replay_) {
    replay_->frame(s);  // the final state, whether or not an animation frame was due
    ReplayResult r;
    r.success = check.success;
    r.verdict = verdict;
    r.columns = {"object", "goal error, physics [mm]", "goal error, pixels [mm]"};
    for (std::size_t i = 0; i < check.objects.size(); ++i) {
      const double physics = i < physics_xy.size() ? (physics_xy[i] - instance_.disk(i).goal).norm() * 1000 : 0;
      r.rows.push_back({std::to_string(instance_.disk(i).id), fixed(physics, 2),
                        check.objects[i].seen ? fixed(check.objects[i].goal_error_mm, 2) : "not seen"});
    }
    files_.replay(*replay_, r);
  }
  return check;
}

}  // namespace rearrange::render
