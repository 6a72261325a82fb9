#include "rearrange/render/canvas.h"

#include <algorithm>
#include <cmath>

namespace rearrange::render {

Image shrink(const Image& src, int w, int h) {
  Image out(w, h);
  for (int y = 0; y < h; ++y) {
    const int y0 = y * src.height / h, y1 = std::max(y0 + 1, (y + 1) * src.height / h);
    for (int x = 0; x < w; ++x) {
      const int x0 = x * src.width / w, x1 = std::max(x0 + 1, (x + 1) * src.width / w);
      long r = 0, g = 0, b = 0;
      for (int sy = y0; sy < y1; ++sy)
        for (int sx = x0; sx < x1; ++sx) {
          const Rgb c = src.at(sx, sy);
          r += c.r, g += c.g, b += c.b;
        }
      const long n = static_cast<long>(y1 - y0) * (x1 - x0);
      out.set(x, y, Rgb{static_cast<std::uint8_t>(r / n), static_cast<std::uint8_t>(g / n), static_cast<std::uint8_t>(b / n)});
    }
  }
  return out;
}

Image fitInto(const Image& image, int width, int height, Rgb background) {
  const double scale = std::min({1.0, static_cast<double>(width) / image.width, static_cast<double>(height) / image.height});
  const Image fitted = scale < 1 ? shrink(image, std::max(1, static_cast<int>(image.width * scale)),
                                          std::max(1, static_cast<int>(image.height * scale)))
                                 : image;
  Image out(width, height, background);
  const int left = (width - fitted.width) / 2, top = (height - fitted.height) / 2;
  for (int y = 0; y < fitted.height; ++y)
    std::copy_n(&fitted.rgb[static_cast<std::size_t>(y) * fitted.width * 3], fitted.width * 3,
                &out.rgb[(static_cast<std::size_t>(y + top) * width + left) * 3]);
  return out;
}

}  // namespace rearrange::render
