#include "rearrange/render/tabletop_view.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include <Eigen/Dense>

#include "rearrange/render/image_limits.h"

namespace rearrange::render {
namespace {

constexpr double kTableThickness = 0.03;

// The robot in ID renders that observe the table: above every object code.
const Rgb kOccluderId{255, 255, 255};

// Unique ID colour of object index i (index + 1 in 24 bits; 0 is the background).
Rgb idColour(std::size_t i) {
  const std::uint32_t code = static_cast<std::uint32_t>(i + 1);
  return {static_cast<std::uint8_t>(code & 0xff), static_cast<std::uint8_t>((code >> 8) & 0xff),
          static_cast<std::uint8_t>((code >> 16) & 0xff)};
}

Eigen::Matrix4f placed(double x, double y, double z, double sx, double sy, double sz, double yaw = 0) {
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  t.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  t.scale(Eigen::Vector3d(sx, sy, sz));
  return t.matrix().cast<float>();
}

// Dashed ring: every other segment of a ring.
Mesh dashedRing(float inner, float outer, int dashes) {
  Mesh m;
  const Eigen::Vector3f n(0, 0, 1);
  const int per = 6;
  for (int d = 0; d < dashes; ++d) {
    const float a0 = 6.2831853f * (2 * d) / (2 * dashes), a1 = 6.2831853f * (2 * d + 1) / (2 * dashes);
    const unsigned base = static_cast<unsigned>(m.positions.size());
    for (int k = 0; k <= per; ++k) {
      const float a = a0 + (a1 - a0) * k / per;
      m.positions.emplace_back(inner * std::cos(a), inner * std::sin(a), 0.f);
      m.positions.emplace_back(outer * std::cos(a), outer * std::sin(a), 0.f);
      m.normals.push_back(n);
      m.normals.push_back(n);
    }
    for (int k = 0; k < per; ++k) {
      const unsigned b = base + 2 * k;
      m.indices.insert(m.indices.end(), {b, b + 1, b + 3, b, b + 3, b + 2});
    }
  }
  return m;
}

double overlayHeight(const TabletopFrame& f) {
  double top = 0;
  for (const DiskPose& d : f.disks) top = std::max(top, d.pose.translation().z() + d.height / 2);
  return top + 0.002;
}

}  // namespace

std::vector<DiskPose> restingDisks(const tabletop::Instance& inst, const tabletop::Arrangement& at, double height) {
  std::vector<DiskPose> out;
  for (std::size_t i = 0; i < inst.size(); ++i) {
    DiskPose d;
    d.index = i;
    d.radius = inst.radius(i);
    d.height = height;
    d.pose.translation() = Eigen::Vector3d(at[i].x(), at[i].y(), height / 2);
    out.push_back(d);
  }
  return out;
}

std::vector<Outline> goalOutlines(const tabletop::Instance& inst) {
  std::vector<Outline> out;
  for (std::size_t i = 0; i < inst.size(); ++i) out.push_back({inst.disk(i).goal, inst.radius(i), objectColour(i), false});
  return out;
}

void addPlanDiagram(const tabletop::Instance& inst, const std::vector<tabletop::Action>& actions, TabletopFrame& frame) {
  // Overlays are unlit and drawn at one height, so where they overlap the last one drawn wins:
  // drawing only the last of identical arrows and outlines gives the same pixels, and a plan
  // that repeats moves costs as many draws as it has distinct moves. Walked backwards for that.
  std::set<std::tuple<double, double, double, double, int>> arrows_seen;
  std::set<std::tuple<double, double, int>> outlines_seen;
  std::vector<Arrow> arrows;
  std::vector<Outline> outlines;
  for (auto a = actions.rbegin(); a != actions.rend(); ++a) {
    const int i = inst.indexOf(a->object);
    if (i < 0) continue;
    const bool to_goal = tabletop::samePose(a->place, inst.disk(i).goal);
    if (arrows_seen.emplace(a->pick.x(), a->pick.y(), a->place.x(), a->place.y(), i).second)
      arrows.push_back({a->pick, a->place, objectColour(i), !to_goal});
    if (!to_goal && outlines_seen.emplace(a->place.x(), a->place.y(), i).second)
      outlines.push_back({a->place, inst.radius(i), objectColour(i), true});
  }
  frame.arrows.insert(frame.arrows.end(), arrows.rbegin(), arrows.rend());
  frame.outlines.insert(frame.outlines.end(), outlines.rbegin(), outlines.rend());
}

TabletopFrame sceneFrame(const tabletop::Instance& inst, const std::vector<tabletop::Action>* actions) {
  TabletopFrame frame;
  frame.table = inst.table();
  frame.disks = restingDisks(inst, inst.startArrangement());
  frame.outlines = goalOutlines(inst);
  if (actions) addPlanDiagram(inst, *actions, frame);
  return frame;
}

TabletopRenderer::TabletopRenderer(std::unique_ptr<GlContext> context) : renderer_(std::move(context)) {
  table_ = renderer_.upload(boxMesh(Eigen::Vector3f(1, 1, 1)));
  disk_ = renderer_.upload(cylinderMesh(1.0f, 1.0f, 96));
  ring_ = renderer_.upload(ringMesh(0.86f, 1.0f, 96));
  ring_dash_ = renderer_.upload(dashedRing(0.86f, 1.0f, 12));
  arrow_ = renderer_.upload(arrowMesh(1.0f, 0.012f, 0.04f, 0.04f));
  buffer_arrow_ = renderer_.upload(arrowMesh(1.0f, 0.006f, 0.03f, 0.03f));
}

std::vector<DrawItem> TabletopRenderer::items(const TabletopFrame& f, bool with_robot, std::optional<double> overlay_z) const {
  std::vector<DrawItem> out;
  const double W = f.table.width, H = f.table.height;
  out.push_back({table_, placed(W / 2, H / 2, -kTableThickness / 2, W, H, kTableThickness), Rgb{222, 206, 178}, false});
  for (const DiskPose& d : f.disks) {
    Eigen::Affine3d t(d.pose);
    t.scale(Eigen::Vector3d(d.radius, d.radius, d.height));
    out.push_back({disk_, t.matrix().cast<float>(), objectColour(d.index), false});
  }
  if (overlay_z) {
    const double z = *overlay_z;
    for (const Outline& o : f.outlines)
      out.push_back({o.dashed ? ring_dash_ : ring_, placed(o.centre.x(), o.centre.y(), z, o.radius, o.radius, 1), o.colour, true});
    for (const Arrow& a : f.arrows) {
      const Eigen::Vector2d d = a.to - a.from;
      const double len = d.norm();
      if (len < 1e-6) continue;
      const double yaw = std::atan2(d.y(), d.x());
      // arrow meshes are 1 long; widths are in metres, so scale only along the arrow
      out.push_back({a.to_buffer ? buffer_arrow_ : arrow_, placed(a.from.x(), a.from.y(), z + 0.001, len, 1, 1, yaw),
                     a.to_buffer ? pale(a.colour) : a.colour, true});
    }
  }
  if (with_robot) out.insert(out.end(), f.robot.begin(), f.robot.end());
  return out;
}

Camera TabletopRenderer::topDownCamera(const tabletop::Table& t, int width, double margin) {
  const double mx = margin * std::max(t.width, t.height);
  const double w = t.width + 2 * mx, h = t.height + 2 * mx;
  const int height = std::max(1, static_cast<int>(std::lround(width * h / w)));
  // widen the view so pixels stay square after rounding the height
  const double view_h = w * height / width;
  const double cy = t.height / 2;
  return Camera::topDown(-mx, cy - view_h / 2, t.width + mx, cy + view_h / 2, width, height);
}

Image TabletopRenderer::topDown(const TabletopFrame& frame, int width, double margin, int supersample) {
  RenderOptions o;
  o.supersample = supersample;
  return renderer_.render(items(frame, true, overlayHeight(frame)), topDownCamera(frame.table, width, margin), o);
}

Camera TabletopRenderer::topDownFittedCamera(const tabletop::Table& t, int width, int height, double margin) {
  const double mx = margin * std::max(t.width, t.height);
  double w = t.width + 2 * mx, h = t.height + 2 * mx;
  if (w * height > h * width) h = w * height / width;
  else w = h * width / height;
  const double cx = t.width / 2, cy = t.height / 2;
  return Camera::topDown(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2, width, height);
}

Image TabletopRenderer::topDownFitted(const TabletopFrame& frame, int width, int height, double margin,
                                      int supersample) {
  RenderOptions o;
  o.supersample = supersample;
  return renderer_.render(items(frame, true, overlayHeight(frame)), topDownFittedCamera(frame.table, width, height, margin), o);
}

Camera TabletopRenderer::perspectiveCamera(const tabletop::Table& t, int width, int height, const OrbitView& view) {
  const double s = std::max(t.width, t.height);
  const double deg = std::acos(-1.0) / 180;
  const double az = view.azimuth_deg * deg, el = view.elevation_deg * deg;
  const Eigen::Vector3d target(t.width / 2, t.height * 0.3, 0.35 * s);
  const Eigen::Vector3d eye =
      target + view.distance * s * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  return Camera::perspective(eye.cast<float>(), target.cast<float>(), static_cast<float>(view.fov_y_deg), width, height);
}

std::vector<DrawItem> TabletopRenderer::scenery(const tabletop::Table& t) const {
  const double W = t.width, H = t.height, s = std::max(W, H);
  const double z = -kFloorDepth;
  std::vector<DrawItem> out;
  // the floor, a square six table sides wide under the table
  out.push_back({table_, placed(W / 2, H / 2, z - 0.005, 6 * s, 6 * s, 0.01), Rgb{200, 203, 208}, false});
  // the table's shadow: its footprint darkened on the floor, a lighter fringe around a darker core
  out.push_back({table_, placed(W / 2, H / 2, z + 0.0005, W * 1.08, H * 1.08, 0.001), Rgb{178, 181, 186}, true});
  out.push_back({table_, placed(W / 2, H / 2, z + 0.001, W * 0.96, H * 0.96, 0.001), Rgb{158, 161, 166}, true});
  // four legs, inset from the corners, from under the top down to the floor
  const double leg = std::clamp(0.06 * s, 0.02, 0.06), inset = leg;
  const double top = -kTableThickness, length = top - z;
  for (const double x : {inset, W - inset})
    for (const double y : {inset, H - inset})
      out.push_back({table_, placed(x, y, z + length / 2, leg, leg, length), Rgb{150, 120, 90}, false});
  return out;
}

Image TabletopRenderer::perspective(const TabletopFrame& frame, int width, int height, int supersample,
                                    const OrbitView& view) {
  RenderOptions o;
  o.supersample = supersample;
  o.background = Rgb{236, 240, 245};
  // seen from the side, outlines lie on the table rather than float above the disks; the floor,
  // the legs and the shadow show where the table stands
  std::vector<DrawItem> drawn = scenery(frame.table);
  const std::vector<DrawItem> scene = items(frame, true, 0.0005);
  drawn.insert(drawn.end(), scene.begin(), scene.end());
  return renderer_.render(drawn, perspectiveCamera(frame.table, width, height, view), o);
}

std::pair<std::int64_t, std::int64_t> TabletopRenderer::idImageSize(const tabletop::Table& t, double px_per_mm) {
  // clamped before the cast: sizes far beyond the limits must not overflow
  const auto side = [&](double metres) {
    return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::min(1e12, std::ceil(metres * 1000.0 * px_per_mm))));
  };
  return {side(t.width), side(t.height)};
}

std::pair<Image, Camera> TabletopRenderer::idRender(const TabletopFrame& frame, double px_per_mm, bool with_robot) {
  const tabletop::Table& t = frame.table;
  const auto [w64, h64] = idImageSize(t, px_per_mm);
  if (w64 > kMaxIdImageSide || h64 > kMaxIdImageSide)
    throw std::invalid_argument("TabletopRenderer::locate: the ID render is beyond image_limits.h");
  const int w = static_cast<int>(w64), h = static_cast<int>(h64);
  // exactly over the table; the view grows by the rounding so pixels stay square
  const double pixel = t.width / (t.width * 1000.0 * px_per_mm);
  const Camera cam = Camera::topDown(0, 0, w * pixel, h * pixel, w, h);
  return {idImage(frame, cam, with_robot), cam};
}

Image TabletopRenderer::idImage(const TabletopFrame& frame, const Camera& cam, bool with_robot) {
  std::vector<DrawItem> drawn;
  for (const DiskPose& d : frame.disks) {
    Eigen::Affine3d tr(d.pose);
    tr.scale(Eigen::Vector3d(d.radius, d.radius, d.height));
    drawn.push_back({disk_, tr.matrix().cast<float>(), idColour(d.index), true});
  }
  if (with_robot)
    for (DrawItem item : frame.robot) {
      item.colour = kOccluderId;
      item.unlit = true;
      drawn.push_back(item);
    }
  RenderOptions o;
  o.shading = Shading::kFlatId;
  o.background = Rgb{0, 0, 0};
  return renderer_.render(drawn, cam, o);
}

namespace {

std::uint32_t codeAt(const Image& img, int x, int y) {
  const Rgb c = img.at(x, y);
  return c.r | (c.g << 8) | (c.b << 16);
}

// Every object's pixel centroid (LocatedObject::centre still in pixel coordinates).
std::vector<LocatedObject> centroids(const Image& img, std::size_t objects) {
  std::vector<double> sx(objects, 0), sy(objects, 0);
  std::vector<LocatedObject> out(objects);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint32_t code = codeAt(img, x, y);
      if (code == 0 || code > objects) continue;
      const std::size_t i = code - 1;
      sx[i] += x + 0.5;
      sy[i] += y + 0.5;
      ++out[i].pixels;
    }
  for (std::size_t i = 0; i < objects; ++i) {
    out[i].index = i;
    if (out[i].pixels == 0) continue;
    out[i].seen = true;
    out[i].centre = Eigen::Vector2d(sx[i] / out[i].pixels, sy[i] / out[i].pixels);
  }
  return out;
}

// Centre of a circle of known radius through edge points (pixel coordinates), by Gauss-Newton
// from `start` on the radial residuals |p - c| - radius.
Eigen::Vector2d fitCircle(const std::vector<Eigen::Vector2d>& points, double radius, Eigen::Vector2d c) {
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::Matrix2d jtj = Eigen::Matrix2d::Zero();
    Eigen::Vector2d jtr = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : points) {
      const Eigen::Vector2d d = p - c;
      const double n = d.norm();
      if (n < 1e-9) continue;
      const Eigen::Vector2d jac = -d / n;  // d(|p - c|)/dc
      jtj += jac * jac.transpose();
      jtr += jac * (n - radius);
    }
    if (std::abs(jtj.determinant()) < 1e-12) break;
    const Eigen::Vector2d step = jtj.ldlt().solve(-jtr);
    c += step;
    if (step.norm() < 1e-6) break;
  }
  return c;
}

}  // namespace

std::vector<LocatedObject> TabletopRenderer::locate(const TabletopFrame& frame, std::size_t objects, double px_per_mm,
                                                    Image* id_image) {
  const auto [img, cam] = idRender(frame, px_per_mm, false);
  std::vector<LocatedObject> out = centroids(img, objects);
  for (LocatedObject& o : out)
    if (o.seen) o.centre = cam.pixelToTable(o.centre.x(), o.centre.y());
  if (id_image) *id_image = img;
  return out;
}

namespace {

// One view's estimates: per object, its centre in table coordinates and how much of its outline
// was in sight (edge points; unbounded for an object nothing hides in the overhead view).
struct ViewEstimate {
  std::vector<Eigen::Vector2d> centre;
  std::vector<std::size_t> support;
};

ViewEstimate estimate(const Image& img, const Camera& cam, const TabletopFrame& frame, std::size_t objects,
                      bool overhead) {
  const std::uint32_t occluder = kOccluderId.r | (kOccluderId.g << 8) | (kOccluderId.b << 16);
  std::vector<LocatedObject> found = centroids(img, objects);
  std::vector<std::vector<Eigen::Vector2d>> edges(objects);
  std::vector<bool> hidden(objects, false);
  std::vector<double> top_z(objects, 0);
  for (const DiskPose& d : frame.disks)
    if (d.index < objects) top_z[d.index] = d.pose.translation().z() + d.height / 2;
  // the outline between an object's pixel and a neighbour that is not the robot: the midpoint
  // of their centres, unbiased to first order; an outline touching the robot is hidden
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint32_t code = codeAt(img, x, y);
      if (code == 0 || code > objects) continue;
      for (int k = 0; k < 4; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (nx < 0 || ny < 0 || nx >= img.width || ny >= img.height) continue;
        const std::uint32_t other = codeAt(img, nx, ny);
        if (other == code) continue;
        if (other == occluder) {
          hidden[code - 1] = true;
          continue;
        }
        edges[code - 1].push_back(
            cam.unproject(x + 0.5 + 0.5 * dx[k], y + 0.5 + 0.5 * dy[k], top_z[code - 1]).head<2>());
      }
    }
  ViewEstimate out;
  out.centre.assign(objects, Eigen::Vector2d::Zero());
  out.support.assign(objects, 0);
  for (const DiskPose& d : frame.disks) {
    const std::size_t i = d.index;
    if (i >= objects || !found[i].seen) continue;
    const Eigen::Vector2d centroid = cam.unproject(found[i].centre.x(), found[i].centre.y(), top_z[i]).head<2>();
    if (overhead && !hidden[i]) {
      out.centre[i] = centroid;
      out.support[i] = SIZE_MAX;
    } else if (edges[i].size() >= TabletopRenderer::kMinOutlinePoints) {
      out.centre[i] = fitCircle(edges[i], d.radius, centroid);
      out.support[i] = edges[i].size();
    }
  }
  return out;
}

}  // namespace

std::vector<LocatedObject> TabletopRenderer::observe(const TabletopFrame& frame, std::size_t objects, double px_per_mm,
                                                     double oblique_azimuth_deg) {
  const auto [overhead_img, overhead_cam] = idRender(frame, px_per_mm, true);
  const ViewEstimate overhead = estimate(overhead_img, overhead_cam, frame, objects, true);

  // the slanted view sees the top faces only (thin slabs at each disk's top), so every outline
  // point lies on the plane it is carried back to
  TabletopFrame tops = frame;
  for (DiskPose& d : tops.disks) {
    d.pose = d.pose * Eigen::Translation3d(0, 0, d.height / 2);
    d.height = 1e-5;
  }
  const tabletop::Table& t = frame.table;
  const double half = 0.55 * std::hypot(t.width, t.height);
  const int side = static_cast<int>(std::min<double>(kMaxIdImageSide, std::ceil(2 * half * 1000 * px_per_mm)));
  std::vector<ViewEstimate> views{overhead};
  // from the side away from the robot, then from either side of it: an arm folded over a place
  // near the robot's edge hides it from the far side
  for (const double turn : {0.0, 90.0, -90.0}) {
    const Camera cam = Camera::obliqueOrthographic(
        Eigen::Vector3f(static_cast<float>(t.width / 2), static_cast<float>(t.height / 2), 0),
        oblique_azimuth_deg + turn, kObliqueElevationDeg, half, half, side, side);
    views.push_back(estimate(idImage(tops, cam, true), cam, tops, objects, false));
  }
  std::vector<LocatedObject> out(objects);
  for (std::size_t i = 0; i < objects; ++i) {
    out[i].index = i;
    const ViewEstimate* best = &views.front();
    for (const ViewEstimate& v : views)
      if (v.support[i] > best->support[i]) best = &v;
    out[i].pixels = best->support[i];
    out[i].seen = best->support[i] > 0;
    if (out[i].seen) out[i].centre = best->centre[i];
  }
  return out;
}

}  // namespace rearrange::render
