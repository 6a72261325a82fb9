#include "rearrange/render/timelapse.h"

#include <gif_lib.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rearrange/common/file_io.h"
#include "rearrange/render/canvas.h"
#include "rearrange/render/text.h"

namespace rearrange::render {
namespace {

constexpr int kTransparent = 255;  // the palette index of unchanged pixels
constexpr int kMinDelayCs = 2;     // browsers show shorter delays as 10 cs

int appendBytes(GifFileType* gif, const GifByteType* data, int length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(gif->UserData);
  out->insert(out->end(), data, data + length);
  return length;
}

// giflib in memory: every call checked, the handle closed however the encode ends.
class MemoryGif {
 public:
  MemoryGif(int width, int height) {
    int error = 0;
    gif_ = EGifOpen(&bytes_, appendBytes, &error);
    if (!gif_) throw std::runtime_error(std::string("EGifOpen: ") + GifErrorString(error));
    EGifSetGifVersion(gif_, true);
    check(EGifPutScreenDesc(gif_, width, height, 8, 0, nullptr), "screen");
    // loop forever (NETSCAPE2.0 application extension)
    const unsigned char loop[3] = {1, 0, 0};
    check(EGifPutExtensionLeader(gif_, APPLICATION_EXT_FUNC_CODE), "loop");
    check(EGifPutExtensionBlock(gif_, 11, "NETSCAPE2.0"), "loop");
    check(EGifPutExtensionBlock(gif_, 3, loop), "loop");
    check(EGifPutExtensionTrailer(gif_), "loop");
  }
  ~MemoryGif() {
    int error = 0;
    if (gif_) EGifCloseFile(gif_, &error);
  }
  MemoryGif(const MemoryGif&) = delete;
  MemoryGif& operator=(const MemoryGif&) = delete;

  // One image block: its rectangle, palette and indices (rw * rh), shown for delay_cs.
  void put(int left, int top, int rw, int rh, const GifColorType* palette, const std::vector<GifByteType>& indices,
           int delay_cs, bool transparent) {
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.DelayTime = delay_cs;
    gcb.TransparentColor = transparent ? kTransparent : NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    check(EGifPutExtension(gif_, GRAPHICS_EXT_FUNC_CODE, 4, ext), "frame control");
    ColorMapObject* map = GifMakeMapObject(256, palette);
    if (!map) throw std::bad_alloc();
    const int ok = EGifPutImageDesc(gif_, left, top, rw, rh, false, map);
    GifFreeMapObject(map);
    check(ok, "frame");
    for (int y = 0; y < rh; ++y)
      check(EGifPutLine(gif_, const_cast<GifByteType*>(&indices[static_cast<std::size_t>(y) * rw]), rw), "line");
  }

  std::vector<std::uint8_t> finish() {
    int error = 0;
    const int ok = EGifCloseFile(gif_, &error);
    gif_ = nullptr;
    if (ok != GIF_OK) throw std::runtime_error(std::string("GIF encoding failed: ") + GifErrorString(error));
    return std::move(bytes_);
  }

 private:
  void check(int ok, const char* what) const {
    if (ok != GIF_OK) throw std::runtime_error(std::string("GIF encoding failed at ") + what + ": " + GifErrorString(gif_->Error));
  }

  std::vector<std::uint8_t> bytes_;
  GifFileType* gif_ = nullptr;
};

}  // namespace

void drawCaption(TextPainter& text, Image& img, const std::string& caption) {
  if (caption.empty()) return;
  int size = std::clamp(img.height / 22, 8, 18);
  while (size > 8 && text.measure(caption, size).first + 8 > img.width) --size;
  const int band = text.measure(caption, size).second + 4;
  for (int y = 0; y < std::min(band, img.height); ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb c = img.at(x, y);
      // 80 % white over the picture, so the text reads on any background
      const auto lift = [](int v) { return static_cast<std::uint8_t>((v + 4 * 255) / 5); };
      img.set(x, y, Rgb{lift(c.r), lift(c.g), lift(c.b)});
    }
  text.draw(img, 4, 2, caption, size, Rgb{20, 20, 20});
}

TimelapseGif::TimelapseGif(std::string path, TimelapseDef def)
    : path_(std::move(path)), def_(def), schedule_(def.max_frames) {
  if (!(def_.fps > 0) || !std::isfinite(def_.fps)) throw std::invalid_argument("TimelapseGif: fps must be positive");
  if (!(def_.speedup >= 0) || !std::isfinite(def_.speedup))
    throw std::invalid_argument("TimelapseGif: speedup must be positive (0: fit max_seconds)");
  if (!(def_.max_seconds > 0.1)) throw std::invalid_argument("TimelapseGif: max_seconds must be above 0.1");
  if (def_.max_frames < 2) throw std::invalid_argument("TimelapseGif: max_frames must be at least 2");
}

TimelapseGif::Kept TimelapseGif::keep(const Image& frame, double time, std::string caption) const {
  Kept k;
  k.time = time;
  k.caption = std::move(caption);
  uLongf size = compressBound(static_cast<uLong>(frame.rgb.size()));
  k.compressed.resize(size);
  if (compress2(k.compressed.data(), &size, frame.rgb.data(), static_cast<uLong>(frame.rgb.size()), 1) != Z_OK)
    throw std::bad_alloc();
  k.compressed.resize(size);
  k.compressed.shrink_to_fit();
  return k;
}

bool TimelapseSchedule::next() {
  const std::size_t index = seen_++;
  if (index % stride_ != 0) return false;
  if (++kept_ > max_frames_) {
    // one too many: keep every other one (indices 0, 2 stride, 4 stride, ...) from now on
    kept_ = (kept_ + 1) / 2;
    stride_ *= 2;
  }
  return true;
}

void TimelapseGif::add(const Image& frame, double time, std::string caption) {
  if (frame.empty()) throw std::invalid_argument("TimelapseGif: empty frame");
  if (!started_) {
    width_ = frame.width;
    height_ = frame.height;
    started_ = true;
  } else if (frame.width != width_ || frame.height != height_) {
    throw std::invalid_argument("TimelapseGif: every frame must have the first frame's size");
  }
  const double last = tail_ || tail_skipped_ ? tail_time_ : kept_.empty() ? time : kept_.back().time;
  if (time < last) throw std::invalid_argument("TimelapseGif: frame times must not decrease");
  tail_skipped_ = false;
  const std::size_t stride = schedule_.stride();
  if (!schedule_.next()) {
    tail_ = frame;
    tail_time_ = time;
    tail_caption_ = std::move(caption);
    return;
  }
  tail_.reset();
  kept_.push_back(keep(frame, time, std::move(caption)));
  if (schedule_.stride() == stride) return;
  std::vector<Kept> half;
  for (std::size_t i = 0; i < kept_.size(); i += 2) half.push_back(std::move(kept_[i]));
  kept_ = std::move(half);
}

void TimelapseGif::skip(double time, std::string caption) {
  if (!started_) throw std::logic_error("TimelapseGif: the first frame is always kept, so never skipped");
  const double last = tail_ || tail_skipped_ ? tail_time_ : kept_.back().time;
  if (time < last) throw std::invalid_argument("TimelapseGif: frame times must not decrease");
  if (schedule_.next()) throw std::logic_error("TimelapseGif: skip() of a frame the time-lapse keeps");
  tail_.reset();
  tail_skipped_ = true;
  tail_time_ = time;
  tail_caption_ = std::move(caption);
}

void TimelapseGif::addTail(const Image& frame) {
  if (!tail_skipped_) return;
  if (frame.width != width_ || frame.height != height_)
    throw std::invalid_argument("TimelapseGif: every frame must have the first frame's size");
  tail_ = frame;
  tail_skipped_ = false;
}

std::vector<std::uint8_t> TimelapseGif::encode(const std::vector<Kept>& frames, double speedup, int w, int h,
                                               TextPainter& text, TimelapseResult& result) const {
  // when each frame is shown [cs from the start]; the end is one frame interval after the last
  const double t0 = frames.front().time, interval = static_cast<double>(schedule_.stride()) / def_.fps;
  const auto at = [&](double t) { return static_cast<int>(std::floor(100 * (t - t0) / speedup + 1e-6)); };
  std::vector<std::size_t> shown{0};
  std::vector<int> start{0};
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const int p = at(frames[i].time);
    if (p - start.back() >= kMinDelayCs) {
      shown.push_back(i);
      start.push_back(p);
    } else if (i + 1 == frames.size()) {
      // the final state replaces the frame too close before it, or follows the first 2 cs on
      if (shown.size() > 1) {
        shown.back() = i;
      } else {
        shown.push_back(i);
        start.push_back(kMinDelayCs);
      }
    }
  }
  const int end = std::max(start.back() + kMinDelayCs, at(frames.back().time + interval));

  MemoryGif gif(w, h);
  Image previous;
  std::vector<GifByteType> r, g, b, indices, packed;
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(width_) * height_ * 3);
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const Kept& f = frames[shown[k]];
    uLongf size = static_cast<uLongf>(raw.size());
    if (uncompress(raw.data(), &size, f.compressed.data(), static_cast<uLong>(f.compressed.size())) != Z_OK ||
        size != raw.size())
      throw std::runtime_error("TimelapseGif: a kept frame does not decompress");
    Image img;
    img.width = width_;
    img.height = height_;
    img.rgb = raw;
    if (w != width_ || h != height_) img = shrink(img, w, h);
    drawCaption(text, img, f.caption);
    const int delay = (k + 1 < shown.size() ? start[k + 1] : end) - start[k];

    // the rectangle that changed since the frame before (all of the first)
    int x0 = 0, y0 = 0, x1 = w - 1, y1 = h - 1;
    const bool diff = !previous.empty();
    if (diff) {
      x0 = w, y0 = h, x1 = -1, y1 = -1;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          if (img.at(x, y) != previous.at(x, y)) {
            x0 = std::min(x0, x), x1 = std::max(x1, x);
            y0 = std::min(y0, y), y1 = std::max(y1, y);
          }
      if (x1 < 0) x0 = y0 = x1 = y1 = 0;  // nothing changed: one transparent pixel
    }
    const int rw = x1 - x0 + 1, rh = y1 - y0 + 1;
    // quantise the changed pixels only; the others become the transparent index
    r.clear(), g.clear(), b.clear();
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Rgb c = img.at(x, y);
        if (diff && c == previous.at(x, y)) continue;
        r.push_back(c.r), g.push_back(c.g), b.push_back(c.b);
      }
    GifColorType palette[256] = {};
    packed.resize(r.size());
    if (!r.empty()) {
      int colours = diff ? 255 : 256;
      if (GifQuantizeBuffer(static_cast<unsigned>(r.size()), 1, &colours, r.data(), g.data(), b.data(), packed.data(),
                            palette) != GIF_OK)
        throw std::runtime_error("TimelapseGif: colour quantisation failed");
    }
    indices.assign(static_cast<std::size_t>(rw) * rh, kTransparent);
    std::size_t next = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (!diff || img.at(x, y) != previous.at(x, y))
          indices[static_cast<std::size_t>(y - y0) * rw + (x - x0)] = packed[next++];
    gif.put(x0, y0, rw, rh, palette, indices, delay, diff);
    previous = std::move(img);
  }
  result.width = w;
  result.height = h;
  result.frames = static_cast<int>(shown.size());
  result.duration_cs = end;
  result.speedup = speedup;
  return gif.finish();
}

bool TimelapseGif::finish(TextPainter& text) {
  if (tail_skipped_) throw std::logic_error("TimelapseGif: the last frame was skipped and its image never added");
  if (kept_.empty() && !tail_) return false;
  if (tail_) kept_.push_back(keep(*tail_, tail_time_, std::move(tail_caption_)));
  tail_.reset();
  const double span = kept_.back().time - kept_.front().time + static_cast<double>(schedule_.stride()) / def_.fps;
  // a little under the limit: the last frame is shown at least 2 cs
  const double speedup = def_.speedup > 0 ? def_.speedup : std::max(1.0, span / (def_.max_seconds - 0.05));
  double scale = 1;
  for (;;) {
    const int w = std::max(1, static_cast<int>(width_ * scale)), h = std::max(1, static_cast<int>(height_ * scale));
    TimelapseResult r;
    std::vector<std::uint8_t> bytes = encode(kept_, speedup, w, h, text, r);
    r.bytes = bytes.size();
    if (bytes.size() <= def_.max_bytes) {
      OutputFile out(path_);
      out.write(bytes.data(), bytes.size());
      out.commit();
      result_ = r;
      kept_.clear();
      return true;
    }
    if (w <= 16 || h <= 16)
      throw std::runtime_error("TimelapseGif: " + std::to_string(kept_.size()) + " frames do not fit into " +
                               std::to_string(def_.max_bytes) + " bytes even at " + std::to_string(w) + " x " +
                               std::to_string(h));
    // the size goes roughly with the area
    scale *= std::clamp(std::sqrt(static_cast<double>(def_.max_bytes) / bytes.size()) * 0.95, 0.5, 0.9);
  }
}

}  // namespace rearrange::render
