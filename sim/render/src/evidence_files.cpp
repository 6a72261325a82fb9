#include "rearrange/render/evidence_files.h"

#include <filesystem>

#include "rearrange/common/input_error.h"
#include "rearrange/render/evidence.h"

namespace rearrange::render {

EvidenceFiles::EvidenceFiles(const EvidenceDef& def) : directory_(def.directory), animation_(def.fps) {
  if (!(def.id_px_per_mm >= 1.0)) throw InputError("--id-resolution: must be at least 1 pixel per mm");
  if (def.width < 16 || def.height < 16 || def.top_width < 16)
    throw InputError("--width/--height: must be at least 16 pixels");
  if (!(def.fps > 0 && def.fps <= 60)) throw InputError("--fps: must be in (0, 60]");
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec || !std::filesystem::is_directory(directory_))
    throw InputError("--render: cannot create directory " + directory_ + (ec ? ": " + ec.message() : ""));
}

void EvidenceFiles::png(const std::string& name, const Image& image) {
  const std::string path = (std::filesystem::path(directory_) / name).string();
  writePng(path, image);
  written_.push_back(path);
}

bool EvidenceFiles::frameDue(double time) {
  if (time + 1e-9 < next_frame_time_) return false;
  next_frame_time_ = time + 1.0 / animation_.framesPerSecond();
  return true;
}

void EvidenceFiles::writeAnimation() {
  if (animation_.frames() == 0) return;
  const std::string gif = (std::filesystem::path(directory_) / "animation.gif").string();
  animation_.write(gif);
  written_.push_back(gif);
  const std::string mp4 = (std::filesystem::path(directory_) / "animation.mp4").string();
  if (writeMp4IfFfmpeg(mp4, animation_.images(), animation_.framesPerSecond())) written_.push_back(mp4);
}

}  // namespace rearrange::render
