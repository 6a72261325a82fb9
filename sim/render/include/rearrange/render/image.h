#pragma once
// RGB images in memory, top row first, and their PNG encoding (libpng); files are written
// atomically (temporary file + rename). Animations are encoded as they come (animation.h).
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

// Whether the ffmpeg program is on the PATH (animation.h encodes MP4 through it).
bool ffmpegAvailable();

// Frames and their size as decoded by giflib (for tests and checks of written files).
struct GifInfo {
  int width = 0, height = 0, frames = 0;
};
GifInfo readGifInfo(const std::string& path);

}  // namespace rearrange::render
