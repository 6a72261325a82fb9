#pragma once
// index.html of an evidence folder (tabletop or lattice; docs/formats.md): the verdict from
// physics and from pixels, the report's numbers as a table (tabletop: per object the goal error
// from physics and from pixels, disturbed, corrections; lattice: per cell the expected and found
// object from physics and from pixels, and the position errors), the summary image, the step
// frames, the animation and a link to the replay. It links only files of the folder that exist.
#include <string>

#include "rearrange/common/json_reader.h"

namespace rearrange::render {

// The page for a report as `rearrange simulate` or `rearrange lattice simulate` writes it (with
// image_check); file names are relative to the folder.
std::string evidenceIndexHtml(const std::string& directory, const Json& report);
// Writes DIRECTORY/index.html (atomically) and returns its path.
std::string writeEvidenceIndex(const std::string& directory, const Json& report);

}  // namespace rearrange::render
