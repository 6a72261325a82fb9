#pragma once
// Pictures of tabletop scenes: the table, the disks (one colour per object, the same in every
// image), goal outlines, pick -> place arrows, and any robot meshes the caller adds. Three uses:
// evidence frames (Phong, top-down or three-quarter perspective), plan diagrams, and the ID
// render that locates every disk from pixels alone.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "rearrange/render/palette.h"
#include "rearrange/render/renderer.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::render {

struct DiskPose {
  std::size_t index = 0;  // index in the instance (colour and ID)
  double radius = 0.05;
  double height = 0.04;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // cylinder centre; table top is z = 0
};

struct Outline {
  Eigen::Vector2d centre;
  double radius = 0.05;
  Rgb colour;
  bool dashed = false;  // buffer poses
};

struct Arrow {
  Eigen::Vector2d from, to;
  Rgb colour;
  bool to_buffer = false;  // drawn thinner and paler
};

struct TabletopFrame {
  tabletop::Table table;
  std::vector<DiskPose> disks;
  std::vector<Outline> outlines;
  std::vector<Arrow> arrows;
  std::vector<DrawItem> robot;  // meshes uploaded by the caller through renderer()
};

// Disks resting on the table at an arrangement (object index -> centre).
std::vector<DiskPose> restingDisks(const tabletop::Instance& instance, const tabletop::Arrangement& at,
                                   double height = 0.04);
// Goal outlines of every object, in its colour.
std::vector<Outline> goalOutlines(const tabletop::Instance& instance);
// The plan as arrows (buffer moves marked) and dashed outlines at buffer poses; a repeated move
// is drawn once (the same pixels), so a long plan costs its distinct moves.
void addPlanDiagram(const tabletop::Instance& instance, const std::vector<tabletop::Action>& actions,
                    TabletopFrame& frame);
// What `rearrange render` draws: the start arrangement with goal outlines and, given actions,
// the plan diagram.
TabletopFrame sceneFrame(const tabletop::Instance& instance,
                         const std::vector<tabletop::Action>* actions = nullptr);

struct LocatedObject {
  std::size_t index = 0;
  bool seen = false;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // pixel centroid in table coordinates
  std::size_t pixels = 0;
};

// The three-quarter camera: it looks at a point above the table centre from azimuth (about z,
// from the +x axis) and elevation (above the table plane), at `distance` times the table's larger
// side. The defaults see a robot at the near (y = 0) side face on and never hide the table.
struct OrbitView {
  double azimuth_deg = 52.4;
  double elevation_deg = 25.3;
  double distance = 3.63;
  double fov_y_deg = 40;
};

class TabletopRenderer {
 public:
  explicit TabletopRenderer(std::unique_ptr<GlContext> context = createOffscreenContext());

  Renderer& renderer() { return renderer_; }
  const Renderer& renderer() const { return renderer_; }

  // Orthographic view of the table with a margin; the height follows from the aspect.
  Image topDown(const TabletopFrame& frame, int width, double margin = 0.04, int supersample = 2);
  static Camera topDownCamera(const tabletop::Table& table, int width, double margin);
  // The same fitted into width x height: the view grows along one axis so pixels stay square.
  Image topDownFitted(const TabletopFrame& frame, int width, int height, double margin = 0.04,
                      int supersample = 2);
  static Camera topDownFittedCamera(const tabletop::Table& table, int width, int height, double margin);
  // The floor's depth below the table top [world m] (pedestals and columns reach down to it).
  static constexpr double kFloorDepth = 0.6;
  // Three-quarter perspective view, robot included, over a floor: the table stands on four legs
  // and casts a shadow (its footprint darkened) on the floor below.
  Image perspective(const TabletopFrame& frame, int width, int height, int supersample = 2,
                    const OrbitView& view = {});
  static Camera perspectiveCamera(const tabletop::Table& table, int width, int height, const OrbitView& view = {});

  // ID render of the disks only (robot hidden, unlit unique colours), exactly over the table at
  // px_per_mm pixels per millimetre, and every disk's pixel centroid in table coordinates.
  std::vector<LocatedObject> locate(const TabletopFrame& frame, std::size_t objects, double px_per_mm = 1.0,
                                    Image* id_image = nullptr);
  // What four cameras see of the table, the frame's robot drawn over the disks in an occluder
  // colour: the overhead ID render, and three parallel views slanted at kObliqueElevationDeg
  // from oblique_azimuth_deg (the side away from the robot, so they see under a lowered arm)
  // and 90 degrees to either side of it, which show the disks' top faces. An object nothing
  // hides overhead is its pixel centroid there; otherwise a circle of its known radius is fitted
  // to the visible part of its top face's outline, carried back to the table from the view that
  // sees most of it; with fewer than kMinOutlinePoints outline points in every view it is not
  // seen. Each top face's height is
  // taken as known (the frame's pose: resting, or at the height the robot holds it at).
  std::vector<LocatedObject> observe(const TabletopFrame& frame, std::size_t objects, double px_per_mm,
                                     double oblique_azimuth_deg);
  static constexpr double kObliqueElevationDeg = 30;
  static constexpr std::size_t kMinOutlinePoints = 12;
  // The ID render's size in pixels for this table (checked against image_limits.h up front).
  static std::pair<std::int64_t, std::int64_t> idImageSize(const tabletop::Table& table, double px_per_mm);

 private:
  // overlays (outlines, arrows) at height overlay_z; none without it
  std::vector<DrawItem> items(const TabletopFrame& frame, bool with_robot, std::optional<double> overlay_z) const;
  // the floor, the table's legs and its shadow (perspective views)
  std::vector<DrawItem> scenery(const tabletop::Table& table) const;
  // The ID image exactly over the table (robot drawn as occluder when asked) and its camera.
  std::pair<Image, Camera> idRender(const TabletopFrame& frame, double px_per_mm, bool with_robot);
  Image idImage(const TabletopFrame& frame, const Camera& camera, bool with_robot);
  Renderer renderer_;
  MeshId table_, disk_, ring_, ring_dash_, arrow_, buffer_arrow_;
};

}  // namespace rearrange::render
