#pragma once
// Annotations on rendered views: labels at table points of a top-down image, and a legend panel
// (colour swatch + text per object) beside any image.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rearrange/render/camera.h"
#include "rearrange/render/image.h"
#include "rearrange/render/text.h"

namespace rearrange::render {

struct LegendEntry {
  Rgb colour;
  std::string text;
};

// At most this many legend columns; beyond them the last entry says how many more there are.
constexpr int kMaxLegendColumns = 8;

// A new image: `view` with a title bar above and legend columns on the right.
Image withLegend(TextPainter& text, const Image& view, const std::string& title,
                 const std::vector<LegendEntry>& entries);

// Text centred at a table point of a top-down camera's image, dark on light backgrounds.
void labelAt(TextPainter& text, Image& image, const Camera& top_down, const Eigen::Vector2d& point,
             const std::string& label, int pixel_size);

// The robot's path so far over a top-down camera's image: a polyline through the points (table
// plane, world metres) blended at `opacity`, `thickness` pixels wide, with a dot at its end.
void drawPath(Image& image, const Camera& top_down, const std::vector<Eigen::Vector2d>& path, Rgb colour,
              double thickness, double opacity = 0.75);

}  // namespace rearrange::render
