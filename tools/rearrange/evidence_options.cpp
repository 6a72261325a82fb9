#include "camera_options.h"

#include <cmath>

#include "rearrange/common/input_error.h"

namespace rearrange::cli {

const std::vector<std::string> kCameraFlags = {"--azimuth", "--elevation", "--distance", "--fov"};
const char* const kCameraUsage =
    "  Three-quarter camera: --azimuth DEG (about z from +x; default 52.4) --elevation DEG (above\n"
    "  the table; 25.3) --distance D (table sizes from the target; 3.63) --fov DEG (vertical; 40).\n";

namespace {

double inRange(const Args& a, const std::string& flag, double fallback, double lo, double hi) {
  const double v = a.number(flag, fallback);
  if (!(v >= lo && v <= hi))
    throw InputError(flag + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     a.text(flag, ""));
  return v;
}

}  // namespace

render::OrbitView orbitView(const Args& a) {
  render::OrbitView v;
  v.azimuth_deg = inRange(a, "--azimuth", v.azimuth_deg, -360, 360);
  v.elevation_deg = inRange(a, "--elevation", v.elevation_deg, 1, 89);
  v.distance = inRange(a, "--distance", v.distance, 0.5, 100);
  v.fov_y_deg = inRange(a, "--fov", v.fov_y_deg, 5, 150);
  return v;
}

}  // namespace rearrange::cli
