// The mobile KR5 rig's reach from a stand (robots/stand_reach.h): the largest radius about the
// stand within which IK (the executor's, tool pointing down) solves every probe point of the
// half disc on the table's side at every probe height, for a few height bands and probe
// densities, next to the figure the simulator uses (kMobileKr5StandReach). A plain program.
//
//   stand_reach
#include <chrono>
#include <cstdio>

#include "rearrange/robots/stand_reach.h"

using namespace rearrange::robots;

int main() {
  const Rig rig = mobileKr5Rig();
  std::printf(
      "# mobile KR5 rig, base clearance %.3f m; stand reach used by the simulator: %.3f m\n",
      MobileBaseDef{}.clearance, kMobileKr5StandReach);
  std::printf("%8s %8s %8s %8s %8s %12s %8s\n", "z_low", "z_high", "heights", "angles", "step",
              "reach [m]", "time [s]");
  // the simulator's probe, a finer one, and lower and higher bands of tool heights
  const auto band = [](double z_high, int heights, int angles, double step) {
    StandReachProbe p;
    p.z_high = z_high;
    p.heights = heights;
    p.angles = angles;
    p.step = step;
    return p;
  };
  for (const StandReachProbe& p :
       {band(0.12, 7, 25, 0.01), band(0.12, 13, 73, 0.005), band(0.08, 7, 25, 0.01),
        band(0.14, 8, 25, 0.01), band(0.20, 11, 25, 0.01)}) {
    const auto t0 = std::chrono::steady_clock::now();
    const double r = measureStandReach(rig, p);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%8.3f %8.3f %8d %8d %8.3f %12.3f %8.2f\n", p.z_low, p.z_high, p.heights, p.angles,
                p.step, r, t);
  }
  return 0;
}
