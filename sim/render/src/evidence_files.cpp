#include "rearrange/render/evidence_files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>

#include "rearrange/common/input_error.h"
#include "rearrange/render/canvas.h"
#include "rearrange/render/evidence.h"
#include "rearrange/render/image_limits.h"
#include "rearrange/render/replay.h"
#include "rearrange/render/text.h"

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
    requireImageSize(def.width + besideWidth(def, table) + 2, def.height, "--width/--height");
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
  const int frame_w = def.top_frames ? def.width : def.width + besideWidth(def, table) + 2;
  const Camera top = TabletopRenderer::topDownCamera(table, def.top_width, 0.04);
  const double w = std::max(frame_w, top.width), h = std::max(frame_h, top.height);
  const double cw = w * 1.35, ch = h + 2 * std::clamp(static_cast<int>(h) / 40, 11, 22);
  const double s = std::min({1.0, kMaxImageSide / cw, kMaxImageSide / ch, std::sqrt(kMaxImagePixels / (cw * ch))});
  return {static_cast<int>(cw * s), static_cast<int>(ch * s)};
}

// The GIF's definition; a bad rate or speedup is refused by the constructor, naming the flag.
TimelapseDef timelapseDef(const EvidenceDef& def) {
  TimelapseDef t;
  t.fps = def.fps > 0 && def.fps <= 60 ? def.fps : 1;
  t.speedup = def.speedup >= 0 && std::isfinite(def.speedup) ? def.speedup : 0;
  return t;
}

}  // namespace

int besideWidth(const EvidenceDef& def, const tabletop::Table& t) {
  if (def.top_frames) return 0;
  const double aspect = t.height > 0 ? t.width / t.height : 1;
  return std::clamp(static_cast<int>(std::lround(def.height * aspect)), std::max(16, def.height / 2),
                    std::max(16, def.width));
}

Image besideTopView(const Image& frame, const Image& top) {
  Image out(frame.width + 2 + top.width, std::max(frame.height, top.height), Rgb{210, 214, 220});
  const auto paste = [&out](const Image& img, int left) {
    for (int y = 0; y < img.height; ++y)
      std::copy_n(&img.rgb[static_cast<std::size_t>(y) * img.width * 3], img.width * 3,
                  &out.rgb[(static_cast<std::size_t>(y) * out.width + left) * 3]);
  };
  paste(frame, 0);
  paste(top, frame.width + 2);
  return out;
}

void checkSpeedup(double speedup) {
  // 0 (the default) fits the episode into 20 s; a factor is at most 10^6
  if (!(speedup == 0 || (speedup > 0 && speedup <= 1e6)))
    throw InputError("--speedup: must be positive and at most 1e6 (simulated seconds per second of the GIF), got " +
                     std::to_string(speedup));
}

EvidenceFiles::EvidenceFiles(const EvidenceDef& def, const tabletop::Table& world_table, double id_px_per_mm)
    : directory_(def.directory),
      fps_(def.fps),
      // a bad rate is refused below, naming --fps
      gif_(inDirectory(def.directory, "animation.gif"), timelapseDef(def)),
      mp4_(inDirectory(def.directory, "animation.mp4"), def.fps > 0 ? def.fps : 1),
      schedule_(timelapseDef(def).max_frames) {
  if (!(def.id_px_per_mm >= 1.0)) throw InputError("--id-resolution: must be at least 1 pixel per mm");
  if (def.width < 16 || def.height < 16 || def.top_width < 16)
    throw InputError("--width/--height: must be at least 16 pixels");
  if (!(def.fps > 0 && def.fps <= 60)) throw InputError("--fps: must be in (0, 60]");
  checkSpeedup(def.speedup);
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

void EvidenceFiles::offerFrame(double time, const std::string& caption, std::function<Image()> render) {
  if (schedule_.next() || mp4_.enabled()) {
    dropped_last_ = nullptr;
    addFrame(render(), time, caption);
    return;
  }
  encoder_.add([this, time, caption] { gif_.skip(time, caption); });
  dropped_last_ = std::move(render);
}

void EvidenceFiles::addFrame(const Image& image, double time, const std::string& caption) {
  encoder_.add([this, image, time, caption] {
    gif_.add(image, time, caption);
    if (!mp4_.enabled()) return;
    Image captioned = image;
    drawCaption(caption_text_, captioned, caption);
    mp4_.add(captioned);
  });
}

void EvidenceFiles::summary(TextPainter& text, const std::vector<std::pair<std::string, Image>>& panels,
                            const std::string& verdict, bool success) {
  Image out(canvas_width_, canvas_height_, Rgb{255, 255, 255});
  const int title = std::clamp(canvas_height_ / 30, 11, 26), caption = std::clamp(canvas_height_ / 45, 10, 18);
  const int top = title * 2, gap = 8;
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const int pw = (canvas_width_ - gap * (n + 1)) / n, ph = canvas_height_ - top - caption * 2 - gap;
  text.draw(out, gap, title / 2, verdict, title, success ? Rgb{23, 111, 44} : Rgb{179, 38, 30});
  if (pw < 1 || ph < 1) return png("summary.png", out);
  // each panel scaled down to its share of the width (keeping its aspect), the row of captions
  // and panels centred in the height below the verdict
  std::vector<Image> fitted;
  int row_h = 0;
  for (const auto& [name, src] : panels) {
    const double s = std::min({1.0, static_cast<double>(pw) / src.width, static_cast<double>(ph) / src.height});
    fitted.push_back(fitInto(src, std::max(1, static_cast<int>(src.width * s)), std::max(1, static_cast<int>(src.height * s))));
    row_h = std::max(row_h, fitted.back().height);
  }
  const int y_caption = top + (ph - row_h) / 2, y_image = y_caption + caption * 2;
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    const int x0 = gap + static_cast<int>(i) * (pw + gap);
    text.draw(out, x0 + pw / 2, y_caption + caption, panels[i].first, caption, Rgb{30, 30, 30}, Anchor::kCentre);
    const Image& img = fitted[i];
    const int left = x0 + (pw - img.width) / 2, y0 = y_image + (row_h - img.height) / 2;
    for (int y = 0; y < img.height && y0 + y < out.height; ++y)
      for (int x = 0; x < img.width && left + x < out.width; ++x) out.set(left + x, y0 + y, img.at(x, y));
  }
  png("summary.png", out);
}

void EvidenceFiles::replay(const ReplayRecorder& recorder, const ReplayResult& result) {
  const std::string path = inDirectory(directory_, "replay.html");
  recorder.write(path, result);
  written_.push_back(path);
}

void EvidenceFiles::writeAnimation() {
  if (dropped_last_) {
    encoder_.add([this, image = dropped_last_()] { gif_.addTail(image); });
    dropped_last_ = nullptr;
  }
  encoder_.drain();
  if (gif_.finish(caption_text_)) written_.push_back(gif_.path());
  const std::string mp4 = inDirectory(directory_, "animation.mp4");
  if (mp4_.finish()) written_.push_back(mp4);
}

}  // namespace rearrange::render
