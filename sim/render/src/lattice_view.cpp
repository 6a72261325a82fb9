#include "rearrange/render/lattice_view.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

#include "rearrange/common/input_error.h"
#include "rearrange/lattice/validator.h"
#include "rearrange/render/annotate.h"
#include "rearrange/render/image_limits.h"

namespace rearrange::render {
namespace {

Eigen::Matrix4f boxMatrix(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double yaw = 0) {
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translate(centre);
  t.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  t.scale(size);
  return t.matrix().cast<float>();
}

struct Move {
  int object, from, to;  // cells
};

// The plan's moves, replayed from the start arrangement up to the first operation it cannot
// replay: each place of a held object is a move from the cell it was picked from.
std::vector<Move> movesOf(const lattice::Instance& inst, const std::vector<lattice::Operation>& ops) {
  std::vector<int> in_cell = inst.start(), picked_from(static_cast<std::size_t>(inst.cells()) + 1, 0);
  std::vector<Move> moves;
  for (const lattice::Operation& op : ops) {
    if (op.cell < 1 || op.cell > inst.cells()) break;
    int& here = in_cell[static_cast<std::size_t>(op.cell - 1)];
    const bool pick_ok = op.pick == lattice::kNoObject ? (op.place == lattice::kNoObject || here == 0) : here == op.pick;
    const bool place_ok = op.place == lattice::kNoObject ||
                          (op.place >= 1 && op.place <= inst.cells() && picked_from[static_cast<std::size_t>(op.place)] != 0);
    if (!pick_ok || !place_ok || (op.pick == lattice::kNoObject && op.place == lattice::kNoObject)) break;
    if (op.pick != lattice::kNoObject) {
      picked_from[static_cast<std::size_t>(op.pick)] = op.cell;
      here = 0;
    }
    if (op.place != lattice::kNoObject) {
      int& from = picked_from[static_cast<std::size_t>(op.place)];
      moves.push_back({op.place, from, op.cell});
      from = 0;
      here = op.place;
    }
  }
  return moves;
}

// v to `digits` significant digits
std::string significant(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

LatticeScene latticeScene(const lattice::Instance& inst, const sim::LatticeTray& tray) {
  LatticeScene s;
  s.rows = tray.rows;
  s.cols = tray.cols;
  s.cell = tray.cell;
  s.object_radius = tray.object_radius;
  s.object_height = tray.object_height;
  for (int c = 1; c <= inst.cells(); ++c) {
    s.cell_centres.push_back(tray.cellCentre(c));
    s.goal.push_back(inst.goalObject(c));
  }
  for (const sim::StaticBox& w : tray.walls()) s.walls.push_back({w.centre, w.size});
  return s;
}

std::vector<Eigen::Isometry3d> startPoses(const LatticeScene& scene, const lattice::Instance& inst) {
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(inst.cells()), Eigen::Isometry3d::Identity());
  for (int c = 1; c <= inst.cells(); ++c) {
    const Eigen::Vector2d& p = scene.cell_centres[static_cast<std::size_t>(c - 1)];
    poses[static_cast<std::size_t>(inst.startObject(c) - 1)].translation() =
        Eigen::Vector3d(p.x(), p.y(), scene.object_height / 2);
  }
  return poses;
}

OrbitView latticeDefaultView() {
  // from the far side of the tray, towards the arm: the cups and the objects they hold are seen
  // in front of the arm rather than behind it
  OrbitView v;
  v.azimuth_deg = 70;
  v.elevation_deg = 14;
  v.distance = 2.6;
  return v;
}

LatticeTrayDrawer::LatticeTrayDrawer(Renderer& renderer)
    : box_(renderer.upload(boxMesh(Eigen::Vector3f(1, 1, 1)))), head_(renderer.upload(arrowMesh(1, 0, 1, 1))) {}

TabletopFrame LatticeTrayDrawer::frame(const LatticeScene& scene, const std::vector<Eigen::Isometry3d>& objects) const {
  TabletopFrame f;
  f.table = tabletop::Table{scene.cols * scene.cell, scene.rows * scene.cell};
  for (std::size_t i = 0; i < objects.size(); ++i) {
    DiskPose d;
    d.index = i;
    d.radius = scene.object_radius;
    d.height = scene.object_height;
    d.pose = objects[i];
    f.disks.push_back(d);
  }
  for (const LatticeScene::Box& w : scene.walls) f.robot.push_back(box(w.centre, w.size, Rgb{150, 120, 90}));
  return f;
}

DrawItem LatticeTrayDrawer::box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, Rgb colour) const {
  return {box_, boxMatrix(centre, size), colour, false};
}

void LatticeTrayDrawer::addPlanDiagram(const LatticeScene& scene, const lattice::Instance& inst,
                                       const std::vector<lattice::Operation>& ops, TabletopFrame& f) const {
  // arrows in cell units, above the objects and to the left of their direction, between the
  // objects' rims and the walls, so that a move and its way back (every move of a 1D lattice
  // lies on one line) are told apart; a repeated move is drawn once (the same pixels)
  const double z = scene.object_height * 1.1, cell = scene.cell;
  std::set<std::tuple<int, int, int>> seen;
  for (const Move& m : movesOf(inst, ops)) {
    if (m.from == m.to || !seen.emplace(m.object, m.from, m.to).second) continue;
    const Eigen::Vector2d a = scene.cell_centres[static_cast<std::size_t>(m.from - 1)];
    const Eigen::Vector2d b = scene.cell_centres[static_cast<std::size_t>(m.to - 1)];
    const Eigen::Vector2d dir = (b - a).normalized(), left(-dir.y(), dir.x());
    const Eigen::Vector2d from = a + kArrowLane * cell * left, to = b + kArrowLane * cell * left;
    const double len = (to - from).norm(), yaw = std::atan2(dir.y(), dir.x());
    const bool to_goal = inst.goalCell(m.object) == m.to;
    const double head = std::min(0.3 * cell, 0.5 * len), shaft = (to_goal ? 0.06 : 0.03) * cell;
    const Rgb colour = to_goal ? objectColour(static_cast<std::size_t>(m.object - 1))
                               : pale(objectColour(static_cast<std::size_t>(m.object - 1)));
    const Eigen::Vector2d mid = from + dir * (len - head) / 2, neck = from + dir * (len - head);
    f.robot.push_back({box_, boxMatrix(Eigen::Vector3d(mid.x(), mid.y(), z), Eigen::Vector3d(len - head, shaft, 1e-4), yaw),
                       colour, true});
    f.robot.push_back({head_, boxMatrix(Eigen::Vector3d(neck.x(), neck.y(), z), Eigen::Vector3d(head, (to_goal ? 0.2 : 0.14) * cell, 1), yaw),
                       colour, true});
  }
}

void addGoalRings(const LatticeScene& scene, TabletopFrame& f) {
  for (std::size_t c = 0; c < scene.goal.size(); ++c)
    f.outlines.push_back({scene.cell_centres[c], scene.object_radius * 1.2,
                          objectColour(static_cast<std::size_t>(scene.goal[c] - 1)), false});
}

void labelLatticeTop(TextPainter& text, Image& top, const Camera& cam, const LatticeScene& scene,
                     const std::vector<Eigen::Vector2d>& object_xy) {
  const double px_per_m = cam.width / (cam.x1 - cam.x0);
  const double cell_px = px_per_m * scene.cell, radius_px = px_per_m * scene.object_radius;
  const std::string widest = std::to_string(scene.cell_centres.size());
  // cell numbers in each cell's upper left corner, where "cN" fits in under half the cell
  const int small = std::max(8, static_cast<int>(cell_px * 0.16));
  if (text.measure("c" + widest, small).first <= 0.45 * cell_px)
    for (std::size_t c = 0; c < scene.cell_centres.size(); ++c)
      labelAt(text, top, cam, scene.cell_centres[c] + Eigen::Vector2d(-0.36, 0.38) * scene.cell, "c" + std::to_string(c + 1), small);
  // object numbers on the objects, where they fit across one
  const int size = std::max(9, static_cast<int>(radius_px * 0.8));
  if (text.measure(widest, size).first <= 2 * radius_px)
    for (std::size_t i = 0; i < object_xy.size(); ++i) labelAt(text, top, cam, object_xy[i], std::to_string(i + 1), size);
}

LatticePicture renderLattice(const lattice::Instance& inst, const lattice::Plan* plan, const LatticePictureDef& def) {
  if (inst.cells() > kMaxDrawnCells)
    throw InputError("instance: a " + std::to_string(inst.rows()) + " x " + std::to_string(inst.cols()) +
                     " lattice is beyond the " + std::to_string(kMaxDrawnCells) + " cells a picture draws");
  const LatticeScene scene = latticeScene(inst, sim::LatticeTray::sized(inst.rows(), inst.cols()));
  const tabletop::Table tray{scene.cols * scene.cell, scene.rows * scene.cell};
  const Camera top_cam = def.fitted ? TabletopRenderer::topDownFittedCamera(tray, def.width, def.height, 0.04)
                                    : TabletopRenderer::topDownCamera(tray, def.width, 0.04);
  if (def.top && !def.fitted) requireImageSize(def.width, top_cam.height, "--width (the height follows the tray)");
  else requireImageSize(def.width, def.height, "--width/--height");
  const double cell_px = top_cam.width / (top_cam.x1 - top_cam.x0) * scene.cell;
  if (cell_px < kMinPixelsPerCell)
    throw InputError("instance: a " + std::to_string(inst.rows()) + " x " + std::to_string(inst.cols()) +
                     " lattice leaves " + significant(cell_px, 2) + " pixels per cell at a width of " +
                     std::to_string(def.width) + " pixels (at least " + significant(kMinPixelsPerCell, 2) + ")");

  LatticePicture out;
  TabletopRenderer renderer(createOffscreenContext(def.gl));
  LatticeTrayDrawer drawer(renderer.renderer());
  const std::vector<Eigen::Isometry3d> poses = startPoses(scene, inst);
  TabletopFrame frame = drawer.frame(scene, poses);
  addGoalRings(scene, frame);
  std::vector<int> moves(static_cast<std::size_t>(inst.cells()), 0);
  std::string title = def.title;
  if (plan) {
    drawer.addPlanDiagram(scene, inst, plan->operations, frame);
    for (const Move& m : movesOf(inst, plan->operations)) ++moves[static_cast<std::size_t>(m.object - 1)];
    const lattice::ValidationResult v = lattice::validatePlan(inst, plan->operations);
    out.plan_valid = v.valid;
    out.plan_reason = v.reason;
    title += (title.empty() ? "" : " | ") + (plan->planner.empty() ? std::string("plan") : plan->planner) + ": " +
             std::to_string(plan->operations.size()) + " operations" +
             (v.valid ? ", distance " + significant(v.cost.distance, 4) + ", cost " + significant(v.cost.total, 4) : ", INVALID");
  }
  out.image = !def.top ? renderer.perspective(frame, def.width, def.height, 2, def.camera)
              : def.fitted ? renderer.topDownFitted(frame, def.width, def.height)
                           : renderer.topDown(frame, def.width);
  if (def.plain) return out;
  TextPainter text;
  if (def.top) {
    std::vector<Eigen::Vector2d> xy;
    for (const Eigen::Isometry3d& p : poses) xy.push_back(p.translation().head<2>());
    labelLatticeTop(text, out.image, top_cam, scene, xy);
  }
  std::vector<LegendEntry> legend;
  for (int o = 1; o <= inst.cells(); ++o) {
    const int k = moves[static_cast<std::size_t>(o - 1)];
    legend.push_back({objectColour(static_cast<std::size_t>(o - 1)),
                      "object " + std::to_string(o) + (plan ? ": " + std::to_string(k) + (k == 1 ? " move" : " moves") : "")});
  }
  out.image = withLegend(text, out.image, title, legend);
  return out;
}

}  // namespace rearrange::render
