#include "picture.h"

#include <cstring>
#include <utility>

#include "rearrange/common/input_error.h"
#include "rearrange/render/image_limits.h"

namespace rearrange::python {

void checkPictureArguments(const std::string& view, std::int64_t width, std::int64_t height) {
  if (view != "top" && view != "perspective")
    throw InputError("view: must be top or perspective, got '" + view + "'");
  for (const auto& [side, name] : {std::pair{width, "width"}, std::pair{height, "height"}})
    if (side < 16 || side > render::kMaxImageSide)
      throw InputError(std::string(name) + ": must be between 16 and " +
                       std::to_string(render::kMaxImageSide) +
                       " pixels (the limit per side), got " + std::to_string(side));
  render::requireImageSize(width, height, "width/height");
}

py::array imageArray(const render::Image& img) {
  py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(img.height),
                                 static_cast<py::ssize_t>(img.width), static_cast<py::ssize_t>(3)});
  std::memcpy(out.mutable_data(), img.rgb.data(), img.rgb.size());
  return std::move(out);
}

}  // namespace rearrange::python
