#include "rearrange/common/build_info.h"

#ifndef REARRANGE_GIT_COMMIT
#define REARRANGE_GIT_COMMIT "unknown"
#endif
#ifndef REARRANGE_VERSION
#define REARRANGE_VERSION "unknown"
#endif

namespace rearrange {

const char* version() { return REARRANGE_VERSION; }
const char* gitCommit() { return REARRANGE_GIT_COMMIT; }

}  // namespace rearrange
