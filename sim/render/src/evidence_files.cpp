#include "rearrange/render/evidence_files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>

#include "rearrange/common/input_error.h"
#include "rearrange/render/canvas.h"
#include "rearrange/render/evidence.h"
#include "rearrange/render/image_limits.h"

namespace rearrange::render {
namespace {

std::string inDirectory(const std::string& directory, const char* name) {
  return (std::filesystem::path(directory) / name).string();
}

// Every image the recorders draw, from the definition and the table alone.
void checkSizes(const EvidenceDef& def, const tabletop::Table& table, double id_px_per_mm) {
  if (def.top_frames) {
    const Camera cam = TabletopRenderer::topDownCamera(table, def.width, 0.04);
    requireImageSize(cam.width, cam.height, "--width (with --view top; the height follows the table)");
  } else {
    requireImageSize(def.width, def.height, "--width/--height");
  }
  const Camera top = TabletopRenderer::topDownCamera(table, def.top_width, 0.04);
  requireImageSize(top.width, top.height, "table size (top-down images " + std::to_string(def.top_width) + " px wide)");
  const auto [w, h] = TabletopRenderer::idImageSize(table, id_px_per_mm);
  requireIdImageSize(w, h, "--id-resolution");
}

// The one size of every still image: the larger of the frames and the top-down images, with room
// for the title bar (withLegend's) and for a legend about a third as wide; within the limits on
// drawn images (then the canvas shrinks, and the images with it).
std::pair<int, int> canvasSize(const EvidenceDef& def, const tabletop::Table& table) {
  const int frame_h = def.top_frames ? TabletopRenderer::topDownCamera(table, def.width, 0.04).height : def.height;
  const Camera top = TabletopRenderer::topDownCamera(table, def.top_width, 0.04);
  const double w = std::max(def.width, top.width), h = std::max(frame_h, top.height);
  const double cw = w * 1.35, ch = h + 2 * std::clamp(static_cast<int>(h) / 40, 11, 22);
  const double s = std::min({1.0, kMaxImageSide / cw, kMaxImageSide / ch, std::sqrt(kMaxImagePixels / (cw * ch))});
  return {static_cast<int>(cw * s), static_cast<int>(ch * s)};
}

}  // namespace

EvidenceFiles::EvidenceFiles(const EvidenceDef& def, const tabletop::Table& world_table, double id_px_per_mm)
    : directory_(def.directory),
      fps_(def.fps),
      // a bad rate is refused below, naming --fps
      gif_(inDirectory(def.directory, "animation.gif"), def.fps > 0 ? def.fps : 1),
      mp4_(inDirectory(def.directory, "animation.mp4"), def.fps > 0 ? def.fps : 1) {
  if (!(def.id_px_per_mm >= 1.0)) throw InputError("--id-resolution: must be at least 1 pixel per mm");
  if (def.width < 16 || def.height < 16 || def.top_width < 16)
    throw InputError("--width/--height: must be at least 16 pixels");
  if (!(def.fps > 0 && def.fps <= 60)) throw InputError("--fps: must be in (0, 60]");
  checkSizes(def, world_table, id_px_per_mm);
  std::tie(canvas_width_, canvas_height_) = canvasSize(def, world_table);
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec || !std::filesystem::is_directory(directory_))
    throw InputError("--render: cannot create directory " + directory_ + (ec ? ": " + ec.message() : ""));
}

void EvidenceFiles::png(const std::string& name, const Image& image) {
  const std::string path = inDirectory(directory_, name.c_str());
  encoder_.add([this, path, image] { writePng(path, fitInto(image, canvas_width_, canvas_height_)); });
  written_.push_back(path);
}

bool EvidenceFiles::frameDue(double time) {
  if (time + 1e-9 < next_frame_time_) return false;
  next_frame_time_ = time + 1.0 / fps_;
  return true;
}

void EvidenceFiles::addFrame(const Image& image) {
  encoder_.add([this, image] {
    gif_.add(image);
    mp4_.add(image);
  });
}

void EvidenceFiles::writeAnimation() {
  encoder_.drain();
  if (gif_.finish()) written_.push_back(gif_.path());
  const std::string mp4 = inDirectory(directory_, "animation.mp4");
  if (mp4_.finish()) written_.push_back(mp4);
}

}  // namespace rearrange::render
