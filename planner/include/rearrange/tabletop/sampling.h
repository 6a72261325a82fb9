#pragma once
// Free-space sampling on the table: uniform candidate centres for a disk, accepted when the disk
// lies on the table and clear of a set of obstacle disks. The caller owns the generator.
#include <optional>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/tabletop/geometry.h"

namespace rearrange::tabletop {

struct Circle {
  Vec2 centre;
  double radius;
};

// Uniform centre for a disk of radius r in [r, W - r] x [r, H - r] (the table's interior).
Vec2 sampleOnTable(const Table& table, double r, Rng& rng);

bool collidesWithAny(const Vec2& p, double r, const std::vector<Circle>& obstacles);

// Up to max_attempts uniform samples; the first free one, or nothing.
std::optional<Vec2> sampleFreePose(const Table& table, double r,
                                   const std::vector<Circle>& obstacles, Rng& rng,
                                   int max_attempts);

}  // namespace rearrange::tabletop
