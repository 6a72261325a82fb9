#include "evidence_options.h"

#include <cmath>

#include "rearrange/common/input_error.h"
#include "rearrange/render/image_limits.h"

namespace rearrange::cli {

const std::vector<std::string> kCameraFlags = {"--azimuth", "--elevation", "--distance", "--fov"};
const std::vector<std::string> kEvidenceFlags = {"--render", "--width",   "--height",    "--fps",      "--id-resolution",
                                                 "--view",   "--azimuth", "--elevation", "--distance", "--fov"};
const char* const kCameraUsage =
    "  Three-quarter camera: --azimuth DEG (about z from +x) --elevation DEG (above the table)\n"
    "  --distance D (table sizes from the target) --fov DEG (vertical); the defaults look from\n"
    "  above the far side at the robot.\n";
const char* const kEvidenceUsage =
    "  Evidence: --width PX --height PX (default 640 x 480; at most 8192 per side and 4096 x 4096\n"
    "  pixels in all, image_limits.h) --fps F (animation frames per simulated\n"
    "  second, default 10) --id-resolution PX_PER_MM (ID render, 1-8) --view perspective|top (the\n"
    "  start, per-step and animation frames; top: from above, --width wide).\n";

namespace {

double inRange(const Args& a, const std::string& flag, double fallback, double lo, double hi) {
  const double v = a.number(flag, fallback);
  if (!(v >= lo && v <= hi))
    throw InputError(flag + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     a.text(flag, ""));
  return v;
}

}  // namespace

render::OrbitView orbitView(const Args& a, const render::OrbitView& defaults) {
  render::OrbitView v = defaults;
  v.azimuth_deg = inRange(a, "--azimuth", v.azimuth_deg, -360, 360);
  v.elevation_deg = inRange(a, "--elevation", v.elevation_deg, 1, 89);
  v.distance = inRange(a, "--distance", v.distance, 0.5, 100);
  v.fov_y_deg = inRange(a, "--fov", v.fov_y_deg, 5, 150);
  return v;
}

std::optional<render::EvidenceDef> evidenceDef(const Args& a, const render::EvidenceDef& defaults) {
  if (!a.has("--render")) return std::nullopt;
  render::EvidenceDef def = defaults;
  def.directory = a.text("--render", "");
  const std::string view = a.text("--view", "perspective");
  if (view != "top" && view != "perspective") throw InputError("--view: must be perspective or top, got '" + view + "'");
  def.top_frames = view == "top";
  const std::int64_t width = a.integer("--width", def.width), height = a.integer("--height", def.height);
  if (width < 16 || width > render::kMaxImageSide || height < 16 || height > render::kMaxImageSide)
    throw InputError("--width/--height: must be between 16 and " + std::to_string(render::kMaxImageSide) + " pixels (the limit per side)");
  // top frames take their height from the table: EvidenceFiles checks them once it is known
  if (!def.top_frames) render::requireImageSize(width, height, "--width/--height");
  def.width = static_cast<int>(width);
  def.height = static_cast<int>(height);
  def.fps = a.number("--fps", def.fps);
  if (!(def.fps > 0 && def.fps <= 60)) throw InputError("--fps: must be in (0, 60], got " + a.text("--fps", ""));
  def.id_px_per_mm = a.number("--id-resolution", def.id_px_per_mm);
  if (!(def.id_px_per_mm >= 1 && def.id_px_per_mm <= 8))
    throw InputError("--id-resolution: must be in [1, 8] pixels per mm, got " + a.text("--id-resolution", ""));
  def.camera = orbitView(a, def.camera);
  return def;
}

}  // namespace rearrange::cli
