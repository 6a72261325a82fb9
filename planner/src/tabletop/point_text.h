#pragma once
// Numbers and points as the tabletop messages print them (9 significant digits).
#include <sstream>
#include <string>

#include "rearrange/tabletop/geometry.h"

namespace rearrange::tabletop {

inline std::string numberText(double x) {
  std::ostringstream ss;
  ss.precision(9);
  ss << x;
  return ss.str();
}

inline std::string pointText(const Vec2& p) { return "[" + numberText(p.x()) + ", " + numberText(p.y()) + "]"; }

}  // namespace rearrange::tabletop
