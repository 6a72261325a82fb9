#pragma once
// Output files are written to a temporary file beside the target and renamed into place, so a
// failure (or a kill) never leaves a partial file behind.
#include <string>

namespace rearrange {

// Throws InputError("PATH: cannot write: REASON") when the file cannot be written.
void writeFileAtomically(const std::string& path, const std::string& content);

// Whole-file read; throws InputError("PATH: cannot read: REASON").
std::string readFile(const std::string& path);

}  // namespace rearrange
