#include "rearrange/render/image_limits.h"

#include "rearrange/common/input_error.h"

namespace rearrange::render {
namespace {

void require(std::int64_t w, std::int64_t h, std::int64_t side, std::int64_t pixels, const std::string& flag,
             const char* what) {
  // the side test first keeps w * h from overflowing
  if (w <= side && h <= side && w * h <= pixels) return;
  throw InputError(flag + ": " + what + " of " + std::to_string(w) + " x " + std::to_string(h) +
                   " pixels is beyond the limit of " + std::to_string(side) + " pixels per side and " +
                   std::to_string(pixels) + " pixels in all");
}

}  // namespace

void requireImageSize(std::int64_t width, std::int64_t height, const std::string& flag) {
  require(width, height, kMaxImageSide, kMaxImagePixels, flag, "an image");
}

void requireIdImageSize(std::int64_t width, std::int64_t height, const std::string& flag) {
  require(width, height, kMaxIdImageSide, kMaxIdImagePixels, flag, "the ID render");
}

}  // namespace rearrange::render
