#pragma once
// What render() and lattice.render() share: the checks of their picture arguments and the image
// as a numpy array.
#include <cstdint>
#include <string>

#include <pybind11/numpy.h>

#include "rearrange/render/image.h"

namespace rearrange::python {
namespace py = pybind11;

// ValueError (InputError) naming view, width or height for values render() refuses: a view
// other than top or perspective, a side beyond 16..kMaxImageSide, an area beyond the limit.
void checkPictureArguments(const std::string& view, std::int64_t width, std::int64_t height);

// A (height, width, 3) uint8 copy of the image.
py::array imageArray(const render::Image& image);

}  // namespace rearrange::python
