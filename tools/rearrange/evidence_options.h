#pragma once
// The evidence flags shared by `simulate` and `lattice simulate`:
//   --render DIR [--width PX] [--height PX] [--fps F] [--id-resolution PX_PER_MM]
//   [--view perspective|top] [--azimuth DEG] [--elevation DEG] [--distance D] [--fov DEG]
// and the three-quarter camera's flags alone, which `render` takes too.
#include <optional>
#include <string>
#include <vector>

#include "args.h"
#include "rearrange/render/evidence.h"
#include "rearrange/render/tabletop_view.h"

namespace rearrange::cli {

extern const std::vector<std::string> kCameraFlags;
extern const std::vector<std::string> kEvidenceFlags;  // the camera flags included
extern const char* const kCameraUsage;
extern const char* const kEvidenceUsage;

// The flags' view over `defaults`; InputError names the flag that is out of range.
render::OrbitView orbitView(const Args& args, const render::OrbitView& defaults = {});

// Empty without --render. Every value is checked before anything is simulated or written.
std::optional<render::EvidenceDef> evidenceDef(const Args& args, const render::EvidenceDef& defaults = {});

}  // namespace rearrange::cli
