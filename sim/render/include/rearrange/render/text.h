#pragma once
// Text on images (labels, legends, titles), rasterised with FreeType from a TrueType font
// (DejaVu Sans from Debian's fonts-dejavu-core) and blended onto the image on the CPU.
#include <memory>
#include <string>

#include "rearrange/render/image.h"

namespace rearrange::render {

enum class Anchor { kTopLeft, kCentre, kLeftMiddle };

class TextPainter {
 public:
  // Throws std::runtime_error when the font cannot be loaded.
  explicit TextPainter(const std::string& font_path = defaultFontPath());
  ~TextPainter();
  TextPainter(const TextPainter&) = delete;
  TextPainter& operator=(const TextPainter&) = delete;

  // Width and height in pixels of a line of text at this pixel size.
  std::pair<int, int> measure(const std::string& text, int pixel_size);
  void draw(Image& image, int x, int y, const std::string& text, int pixel_size, Rgb colour,
            Anchor anchor = Anchor::kTopLeft);

  static std::string defaultFontPath();

 private:
  struct Face;
  std::unique_ptr<Face> face_;
};

}  // namespace rearrange::render
