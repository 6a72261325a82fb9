#include "rearrange/render/pixel_observer.h"

#include <cmath>
#include <memory>

#include "rearrange/render/robot_view.h"
#include "rearrange/robots/presets.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/sim/world.h"

namespace rearrange::render {
namespace {

struct Eyes {
  tabletop::Instance instance;
  double scale, disk_height, px_per_mm;
  GlBackend gl;
  std::unique_ptr<TabletopRenderer> renderer;
  std::unique_ptr<RobotDrawer> drawer;
  const robots::RobotModel* drawn = nullptr;  // the model the drawer uploaded

  std::vector<std::optional<Eigen::Vector2d>> see(const sim::World& world) {
    if (!renderer) renderer = std::make_unique<TabletopRenderer>(createOffscreenContext(gl));
    if (drawn != &world.robot()) {
      drawer = std::make_unique<RobotDrawer>(renderer->renderer(), world.robot());
      drawn = &world.robot();
    }
    TabletopFrame frame;
    frame.table = tabletop::Table{instance.table().width * scale, instance.table().height * scale};
    for (std::size_t i = 0; i < world.diskCount(); ++i)
      frame.disks.push_back({i, instance.radius(i) * scale, disk_height, world.diskPose(i)});
    frame.robot = drawer->items(world.robot().linkPoses(world.robotBase(), world.jointPositions()));
    // the slanted camera stands on the side of the table away from the robot's base: the
    // arm's first joint, wherever a mobile base has driven it
    const Eigen::VectorXd q = world.jointPositions();
    const int first_arm = instance.robot().type == tabletop::RobotType::kMobile ? robots::kMobileBaseJoints : 0;
    const Eigen::Vector2d base =
        world.robot().linkPoses(world.robotBase(), q)[static_cast<std::size_t>(first_arm)].translation().head<2>();
    const Eigen::Vector2d away = Eigen::Vector2d(frame.table.width / 2, frame.table.height / 2) - base;
    const double azimuth = std::atan2(away.y(), away.x()) * 180 / M_PI;
    const std::vector<LocatedObject> located = renderer->observe(frame, world.diskCount(), px_per_mm / scale, azimuth);
    std::vector<std::optional<Eigen::Vector2d>> seen(located.size());
    for (std::size_t i = 0; i < located.size(); ++i)
      if (located[i].seen) seen[i] = located[i].centre / scale;
    return seen;
  }
};

}  // namespace

sim::TableObserver pixelObserver(const tabletop::Instance& instance, double world_scale, double disk_height,
                                 double px_per_mm, GlBackend gl) {
  auto eyes =
      std::make_shared<Eyes>(Eyes{instance, world_scale, disk_height, px_per_mm, gl, nullptr, nullptr, nullptr});
  return [eyes](const sim::World& world) { return eyes->see(world); };
}

void usePixelEyes(sim::SimConfig& config, const tabletop::Instance& instance, double px_per_mm, GlBackend gl) {
  if (!config.closed_loop || config.closed_loop->observe != sim::ObserveMode::kPixels || config.table_observer) return;
  const double scale = sim::worldScaleFor(instance, config);
  config.table_observer = pixelObserver(instance, scale, config.disk_height * scale, px_per_mm, gl);
}

}  // namespace rearrange::render
