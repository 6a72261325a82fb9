#include "rearrange/tabletop/sampling.h"

namespace rearrange::tabletop {

Vec2 sampleOnTable(const Table& table, double r, Rng& rng) {
  const double x = uniformReal(rng, r, table.width - r);
  const double y = uniformReal(rng, r, table.height - r);
  return Vec2(x, y);
}

bool collidesWithAny(const Vec2& p, double r, const std::vector<Circle>& obstacles) {
  for (const Circle& c : obstacles)
    if (disksCollide(p, r, c.centre, c.radius)) return true;
  return false;
}

std::optional<Vec2> sampleFreePose(const Table& table, double r, const std::vector<Circle>& obstacles,
                                   Rng& rng, int max_attempts) {
  for (int k = 0; k < max_attempts; ++k) {
    const Vec2 p = sampleOnTable(table, r, rng);
    if (!collidesWithAny(p, r, obstacles)) return p;
  }
  return std::nullopt;
}

}  // namespace rearrange::tabletop
