#include "rearrange/render/image_check.h"

#include <algorithm>
#include <limits>

namespace rearrange::render {

ImageCheck checkFromPixels(TabletopRenderer& renderer, const tabletop::Instance& instance, double world_scale,
                           double disk_height, const std::vector<Eigen::Isometry3d>& disks,
                           const std::vector<Eigen::Vector2d>& physics_xy, const ImageCheckDef& def) {
  TabletopFrame frame;
  frame.table = tabletop::Table{instance.table().width * world_scale, instance.table().height * world_scale};
  for (std::size_t i = 0; i < disks.size(); ++i)
    frame.disks.push_back({i, instance.radius(i) * world_scale, disk_height, disks[i]});
  // pixels per world millimetre that give px_per_mm per instance millimetre
  const auto located = renderer.locate(frame, instance.size(), def.px_per_mm / world_scale);

  ImageCheck check;
  check.px_per_mm = def.px_per_mm;
  check.success = true;
  for (std::size_t i = 0; i < instance.size(); ++i) {
    ObjectImageCheck o;
    o.id = instance.disk(i).id;
    o.seen = located[i].seen;
    if (o.seen) {
      o.position = located[i].centre / world_scale;
      o.goal_error_mm = (o.position - instance.disk(i).goal).norm() * 1000;
      if (i < physics_xy.size()) o.disagreement_mm = (o.position - physics_xy[i]).norm() * 1000;
    } else {
      o.goal_error_mm = std::numeric_limits<double>::infinity();
    }
    check.success = check.success && o.seen && o.goal_error_mm <= def.tolerance_mm;
    check.max_goal_error_mm = std::max(check.max_goal_error_mm, o.goal_error_mm);
    check.max_disagreement_mm = std::max(check.max_disagreement_mm, o.disagreement_mm);
    if (o.disagreement_mm > def.flag_mm || !o.seen) check.flagged.push_back(o.id);
    check.objects.push_back(o);
  }
  return check;
}

}  // namespace rearrange::render
