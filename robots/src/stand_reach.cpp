#include "rearrange/robots/stand_reach.h"

#include <cmath>
#include <stdexcept>

namespace rearrange::robots {

double measureStandReach(const Rig& rig, const StandReachProbe& probe) {
  if (!rig.mobile()) throw std::invalid_argument("measureStandReach: the rig has no mobile base");
  if (probe.heights < 1 || probe.angles < 2 || !(probe.step > 0) || !(probe.max_radius > 0))
    throw std::invalid_argument(
        "measureStandReach: heights >= 1, angles >= 2, step > 0 and max_radius > 0 expected");
  // the base at (0, -clearance) facing +y: the stand is the origin, the table is y >= 0
  VectorXd seed = rig.home;
  seed[0] = 0;
  seed[1] = -probe.clearance;
  seed[2] = M_PI / 2;
  const auto solvedAt = [&](double x, double y) {
    for (int k = 0; k < probe.heights; ++k) {
      const double z = probe.heights == 1
                           ? probe.z_low
                           : probe.z_low + (probe.z_high - probe.z_low) * k / (probe.heights - 1);
      if (!solveToolDown(rig, rig.model, Vector3d(x, y, z), seed).ok) return false;
    }
    return true;
  };
  if (!solvedAt(0, 0)) return 0;
  double reached = 0;
  for (int i = 1;; ++i) {
    const double r = std::min(probe.max_radius, probe.step * i);
    for (int a = 0; a < probe.angles; ++a) {
      const double t = M_PI * a / (probe.angles - 1);
      if (!solvedAt(r * std::cos(t), r * std::sin(t))) return reached;
    }
    reached = r;
    if (r >= probe.max_radius) return reached;
  }
}

}  // namespace rearrange::robots
