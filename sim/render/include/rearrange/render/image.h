#pragma once
// RGB images in memory, top row first, and their PNG and GIF encodings (libpng, giflib). Files
// are written atomically (temporary file + rename).
#include <cstdint>
#include <string>
#include <vector>

namespace rearrange::render {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row-major, top row first

  Image() = default;
  Image(int w, int h, Rgb fill = {});
  Rgb at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void set(int x, int y, Rgb c) {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    rgb[i] = c.r;
    rgb[i + 1] = c.g;
    rgb[i + 2] = c.b;
  }
  bool empty() const { return width == 0 || height == 0; }
};

std::vector<std::uint8_t> encodePng(const Image& image);
void writePng(const std::string& path, const Image& image);
// Throws InputError for files that are not 8-bit RGB/RGBA PNGs.
Image readPng(const std::string& path);

// An animated GIF built frame by frame; each frame gets its own quantised palette.
class GifAnimation {
 public:
  explicit GifAnimation(double frames_per_second) : fps_(frames_per_second) {}
  void add(const Image& frame);
  std::size_t frames() const { return frames_.size(); }
  // Encodes every frame (median-cut quantised to 256 colours) and writes the file atomically.
  void write(const std::string& path) const;
  std::vector<std::uint8_t> encode() const;
  const std::vector<Image>& images() const { return frames_; }
  double framesPerSecond() const { return fps_; }

 private:
  double fps_;
  std::vector<Image> frames_;
};

// Encodes frames as H.264 MP4 with the ffmpeg program when it is installed (Debian's ffmpeg),
// piping raw RGB frames to it; written to a temporary file and renamed. Returns false, writing
// nothing, when ffmpeg is not on the PATH; throws std::runtime_error when it fails.
bool writeMp4IfFfmpeg(const std::string& path, const std::vector<Image>& frames, double frames_per_second);
bool ffmpegAvailable();

// Frames and their size as decoded by giflib (for tests and checks of written files).
struct GifInfo {
  int width = 0, height = 0, frames = 0;
};
GifInfo readGifInfo(const std::string& path);

}  // namespace rearrange::render
