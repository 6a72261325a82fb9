#include "rearrange/render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace rearrange::render {

struct TextPainter::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  int ascender = 0;  // of the current size, pixels
};

std::string TextPainter::defaultFontPath() {
  for (const char* p : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                        "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf"})
    if (std::filesystem::exists(p)) return p;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

TextPainter::TextPainter(const std::string& font_path) : face_(std::make_unique<Face>()) {
  if (FT_Init_FreeType(&face_->library)) throw std::runtime_error("FreeType: cannot initialise");
  if (FT_New_Face(face_->library, font_path.c_str(), 0, &face_->face)) {
    FT_Done_FreeType(face_->library);
    throw std::runtime_error("FreeType: cannot load font " + font_path + " (install fonts-dejavu-core)");
  }
}

TextPainter::~TextPainter() {
  FT_Done_Face(face_->face);
  FT_Done_FreeType(face_->library);
}

std::pair<int, int> TextPainter::measure(const std::string& text, int pixel_size) {
  FT_Set_Pixel_Sizes(face_->face, 0, static_cast<FT_UInt>(pixel_size));
  int w = 0;
  for (unsigned char ch : text) {
    if (FT_Load_Char(face_->face, ch, FT_LOAD_DEFAULT)) continue;
    w += static_cast<int>(face_->face->glyph->advance.x >> 6);
  }
  const int h = static_cast<int>((face_->face->size->metrics.ascender - face_->face->size->metrics.descender) >> 6);
  return {w, h};
}

void TextPainter::draw(Image& image, int x, int y, const std::string& text, int pixel_size, Rgb colour, Anchor anchor) {
  const auto [tw, th] = measure(text, pixel_size);
  if (anchor == Anchor::kCentre) {
    x -= tw / 2;
    y -= th / 2;
  } else if (anchor == Anchor::kLeftMiddle) {
    y -= th / 2;
  }
  FT_Face f = face_->face;
  const int baseline = y + static_cast<int>(f->size->metrics.ascender >> 6);
  int pen = x;
  for (unsigned char ch : text) {
    if (FT_Load_Char(f, ch, FT_LOAD_RENDER)) continue;
    const FT_Bitmap& bm = f->glyph->bitmap;
    const int left = pen + f->glyph->bitmap_left, top = baseline - f->glyph->bitmap_top;
    for (unsigned r = 0; r < bm.rows; ++r)
      for (unsigned c = 0; c < bm.width; ++c) {
        const int px = left + static_cast<int>(c), py = top + static_cast<int>(r);
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
        const int a = bm.buffer[r * bm.pitch + c];
        if (a == 0) continue;
        const Rgb under = image.at(px, py);
        const auto mix = [a](int fg, int bg) { return static_cast<std::uint8_t>((fg * a + bg * (255 - a) + 127) / 255); };
        image.set(px, py, Rgb{mix(colour.r, under.r), mix(colour.g, under.g), mix(colour.b, under.b)});
      }
    pen += static_cast<int>(f->glyph->advance.x >> 6);
  }
}

}  // namespace rearrange::render
