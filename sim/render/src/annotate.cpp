#include "rearrange/render/annotate.h"

#include <algorithm>
#include <cmath>

namespace rearrange::render {
namespace {

void fillRect(Image& img, int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) img.set(x, y, c);
}

}  // namespace

Image withLegend(TextPainter& text, const Image& view, const std::string& title,
                 const std::vector<LegendEntry>& all_entries) {
  const int size = std::clamp(view.height / 40, 11, 22);
  const int line = size * 3 / 2, swatch = size;
  const int per_column = std::max(1, (view.height - line) / line);
  // at most kMaxLegendColumns columns, the last line counting the rest: the image's width must
  // not grow with the number of objects
  const std::size_t cap = static_cast<std::size_t>(kMaxLegendColumns) * per_column;
  std::vector<LegendEntry> capped;
  if (all_entries.size() > cap) {
    capped.assign(all_entries.begin(), all_entries.begin() + static_cast<std::ptrdiff_t>(cap - 1));
    capped.push_back({Rgb{255, 255, 255}, "... and " + std::to_string(all_entries.size() - (cap - 1)) + " more"});
  }
  const std::vector<LegendEntry>& entries = capped.empty() ? all_entries : capped;
  const int title_h = title.empty() ? 0 : line + size / 2;
  int text_w = 0;
  for (const auto& e : entries) text_w = std::max(text_w, text.measure(e.text, size).first);
  const int columns_needed = entries.empty() ? 0 : 1 + static_cast<int>(entries.size() * line) / std::max(1, view.height - line);
  const int col_w = swatch + size / 2 + text_w + size;
  const int legend_w = entries.empty() ? 0 : columns_needed * col_w + size / 2;
  Image out(view.width + legend_w, view.height + title_h, Rgb{255, 255, 255});
  for (int y = 0; y < view.height; ++y)
    std::copy_n(&view.rgb[static_cast<std::size_t>(y) * view.width * 3], view.width * 3,
                &out.rgb[(static_cast<std::size_t>(y + title_h) * out.width) * 3]);
  if (!title.empty()) text.draw(out, size / 2, size / 4, title, size, Rgb{30, 30, 30});
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int col = static_cast<int>(i) / per_column, row = static_cast<int>(i) % per_column;
    const int x = view.width + size / 2 + col * col_w, y = title_h + size / 2 + row * line;
    fillRect(out, x, y, x + swatch, y + swatch, entries[i].colour);
    text.draw(out, x + swatch + size / 2, y + swatch / 2, entries[i].text, size, Rgb{30, 30, 30}, Anchor::kLeftMiddle);
  }
  return out;
}

void labelAt(TextPainter& text, Image& image, const Camera& cam, const Eigen::Vector2d& p, const std::string& label,
             int pixel_size) {
  const Eigen::Vector2d px = cam.tableToPixel(p.x(), p.y());
  // a light halo keeps the label readable on any disk colour
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      if (dx || dy)
        text.draw(image, static_cast<int>(px.x()) + dx, static_cast<int>(px.y()) + dy, label, pixel_size,
                  Rgb{255, 255, 255}, Anchor::kCentre);
  text.draw(image, static_cast<int>(px.x()), static_cast<int>(px.y()), label, pixel_size, Rgb{20, 20, 20}, Anchor::kCentre);
}

}  // namespace rearrange::render

namespace rearrange::render {

void drawPath(Image& img, const Camera& cam, const std::vector<Eigen::Vector2d>& path, Rgb colour, double thickness,
              double opacity) {
  if (path.empty()) return;
  // each pixel is painted once, however many segments cover it, so the line blends evenly
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(img.width) * img.height, 0);
  const double r = thickness / 2;
  const auto disc = [&](const Eigen::Vector2d& c, double radius) {
    for (int y = static_cast<int>(std::floor(c.y() - radius)); y <= static_cast<int>(std::ceil(c.y() + radius)); ++y)
      for (int x = static_cast<int>(std::floor(c.x() - radius)); x <= static_cast<int>(std::ceil(c.x() + radius)); ++x) {
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
        if ((Eigen::Vector2d(x + 0.5, y + 0.5) - c).squaredNorm() > radius * radius) continue;
        covered[static_cast<std::size_t>(y) * img.width + x] = 1;
      }
  };
  Eigen::Vector2d last = cam.tableToPixel(path.front().x(), path.front().y());
  disc(last, r);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d p = cam.tableToPixel(path[i].x(), path[i].y());
    const int steps = static_cast<int>(std::ceil((p - last).norm() / std::max(0.5, r / 2)));
    for (int k = 1; k <= steps; ++k) disc(last + (p - last) * (static_cast<double>(k) / steps), r);
    last = p;
  }
  disc(last, r * 2.5);  // where the robot is now
  const auto mix = [opacity](int fg, int bg) { return static_cast<std::uint8_t>(std::lround(fg * opacity + bg * (1 - opacity))); };
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (covered[static_cast<std::size_t>(y) * img.width + x]) {
        const Rgb u = img.at(x, y);
        img.set(x, y, Rgb{mix(colour.r, u.r), mix(colour.g, u.g), mix(colour.b, u.b)});
      }
}

}  // namespace rearrange::render
