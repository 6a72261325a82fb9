#pragma once
// Limits on the size of every image the renderer draws. They are checked before anything is
// drawn, where the size is parsed or derived, so a huge size is bad input naming its flag
// (exit 2), never an allocation failure half way through a run. What one image costs at the
// limit: a shaded image of 16 Mi pixels is drawn at up to 2 x 2 supersampling into an RGBA and a
// depth buffer (512 MiB) and kept as RGB (48 MiB); an ID render of 64 Mi pixels takes 704 MiB.
#include <cstdint>
#include <string>

namespace rearrange::render {

constexpr std::int64_t kMaxImageSide = 8192;                 // [px] per side, shaded images
constexpr std::int64_t kMaxImagePixels = 4096 * 4096;        // [px] width x height, shaded
constexpr std::int64_t kMaxIdImageSide = 16384;              // [px] per side, ID renders
constexpr std::int64_t kMaxIdImagePixels = 8192 * 8192;      // [px] width x height, ID renders

// Throws InputError("FLAG: W x H pixels is beyond the limit of ...") for shaded images.
void requireImageSize(std::int64_t width, std::int64_t height, const std::string& flag);
// The same for the ID render that locates objects from pixels.
void requireIdImageSize(std::int64_t width, std::int64_t height, const std::string& flag);

}  // namespace rearrange::render
