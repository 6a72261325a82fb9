// Compiled into programs linked against an installed rearrange (see rearrangeConfig.cmake): it
// tells the libraries where the tree's data is, before main() runs.
#include "rearrange/robots/data_directory.h"

namespace {

const bool kDataDirectorySet = (rearrange::robots::setDataDirectory(REARRANGE_INSTALLED_DATA_DIR), true);

}  // namespace
