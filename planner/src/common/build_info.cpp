#include "rearrange/common/build_info.h"

#include "rearrange_git_commit.h"  // written at every build (cmake/git_commit.cmake)
#ifndef REARRANGE_VERSION
#define REARRANGE_VERSION "unknown"
#endif

namespace rearrange {

const char* version() { return REARRANGE_VERSION; }
const char* gitCommit() { return REARRANGE_GIT_COMMIT; }

}  // namespace rearrange
