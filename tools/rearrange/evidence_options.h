#pragma once
// The three-quarter camera's flags, shared by render and simulate:
//   --azimuth DEG --elevation DEG --distance TABLE_SIZES --fov DEG
#include <string>
#include <vector>

#include "args.h"
#include "rearrange/render/tabletop_view.h"

namespace rearrange::cli {

extern const std::vector<std::string> kCameraFlags;
extern const char* const kCameraUsage;

// The flags' view over the defaults; InputError names the flag that is out of range.
render::OrbitView orbitView(const Args& args);

}  // namespace rearrange::cli
