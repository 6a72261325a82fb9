#pragma once
// Object colours: one per object index, the same in every image and legend. The first
// kDistinctColours are chosen far apart in CIELAB (greedy max-min distance over an sRGB grid,
// mid lightness so dark labels stay readable, away from the table, tray and backgrounds); past
// them the hues follow the golden ratio and may come close.
#include <cstddef>

#include "rearrange/render/image.h"

namespace rearrange::render {

constexpr std::size_t kDistinctColours = 48;

// Colour of the object at this index of the instance (stable for a given build of the palette).
Rgb objectColour(std::size_t index);

// Halfway to white: moves that do not reach the goal in plan diagrams.
Rgb pale(Rgb c);

// CIE76 colour difference (Euclidean distance in CIELAB, D65); about 2.3 is just noticeable.
double colourDifference(Rgb a, Rgb b);

}  // namespace rearrange::render
