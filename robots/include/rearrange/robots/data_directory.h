#pragma once
// Where the testbed's run-time data (the robot models) lives, found at run time so that an
// installed tree can be moved: first $REARRANGE_DATA_DIR, then a folder a program set (the CMake
// package's hook does this for programs linked against an installed rearrange), then
// <folder of the running executable>/../share/rearrange, which holds for the installed
// `rearrange` program and for everything in a build tree (build/share/rearrange links to the
// sources' data).
#include <string>

namespace rearrange::robots {

// The data folder (holding robots/); throws std::runtime_error naming every place it looked.
std::string dataDirectory();

// The folder used when $REARRANGE_DATA_DIR is not set; empty restores the search.
void setDataDirectory(const std::string& path);

}  // namespace rearrange::robots
