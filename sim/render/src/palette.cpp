#include "rearrange/render/palette.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace rearrange::render {
namespace {

using Lab = std::array<double, 3>;

Lab toLab(Rgb c) {
  // sRGB -> linear -> XYZ (D65) -> CIELAB
  const auto linear = [](std::uint8_t u) {
    const double v = u / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const double r = linear(c.r), g = linear(c.g), b = linear(c.b);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  const auto f = [](double t) { return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116; };
  return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}

double distance(const Lab& a, const Lab& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

Rgb hsv(double h, double s, double v) {
  const double c = v * s, hp = h * 6.0, x = c * (1 - std::fabs(std::fmod(hp, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1) r = c, g = x;
  else if (hp < 2) r = x, g = c;
  else if (hp < 3) g = c, b = x;
  else if (hp < 4) g = x, b = c;
  else if (hp < 5) r = x, b = c;
  else r = c, b = x;
  const double m = v - c;
  const auto q = [&](double u) { return static_cast<std::uint8_t>(std::lround(255 * (u + m))); };
  return {q(r), q(g), q(b)};
}

std::vector<Rgb> distinctColours() {
  // the scenery each colour must stand apart from: table, tray walls, backgrounds, text
  const std::vector<Rgb> scenery = {{222, 206, 178}, {150, 120, 90}, {236, 240, 245}, {255, 255, 255}, {30, 30, 30}};
  std::vector<Rgb> candidates;
  std::vector<Lab> labs;
  for (int r = 0; r <= 255; r += 17)
    for (int g = 0; g <= 255; g += 17)
      for (int b = 0; b <= 255; b += 17) {
        const Rgb c{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
        const Lab lab = toLab(c);
        // mid lightness: dark labels read on it, and shading keeps it apart from its neighbours
        if (lab[0] < 40 || lab[0] > 85) continue;
        candidates.push_back(c);
        labs.push_back(lab);
      }
  // nearest[i]: candidate i's distance to the nearest colour taken (or scenery)
  std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::infinity());
  const auto take = [&](const Lab& lab) {
    for (std::size_t i = 0; i < candidates.size(); ++i) nearest[i] = std::min(nearest[i], distance(labs[i], lab));
  };
  for (const Rgb& s : scenery) take(toLab(s));
  std::vector<Rgb> out;
  while (out.size() < kDistinctColours) {
    const std::size_t best = static_cast<std::size_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
    out.push_back(candidates[best]);
    take(labs[best]);
  }
  return out;
}

}  // namespace

Rgb objectColour(std::size_t index) {
  static const std::vector<Rgb> distinct = distinctColours();
  if (index < distinct.size()) return distinct[index];
  const double h = std::fmod(0.02 + 0.61803398875 * static_cast<double>(index), 1.0);
  const double s = index % 3 == 1 ? 0.55 : 0.75, v = index % 2 == 0 ? 0.90 : 0.72;
  return hsv(h, s, v);
}

Rgb pale(Rgb c) {
  return {static_cast<std::uint8_t>((c.r + 255) / 2), static_cast<std::uint8_t>((c.g + 255) / 2),
          static_cast<std::uint8_t>((c.b + 255) / 2)};
}

double colourDifference(Rgb a, Rgb b) { return distance(toLab(a), toLab(b)); }

}  // namespace rearrange::render
