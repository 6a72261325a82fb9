#pragma once
// One size for the still images of an evidence folder, so that its frames tile: each image is
// centred on a canvas of that size, scaled down (by area averaging) only where it is larger.
#include "rearrange/render/image.h"

namespace rearrange::render {

// The image at w x h, not larger than it: every pixel the mean of the source pixels it covers.
Image shrink(const Image& image, int w, int h);

Image fitInto(const Image& image, int width, int height, Rgb background = Rgb{255, 255, 255});

}  // namespace rearrange::render
