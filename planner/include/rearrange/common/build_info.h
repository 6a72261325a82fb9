#pragma once
// Which build this is: the project version and the git commit it was configured from ("-dirty"
// when the tree had changes then; "unknown" outside a git checkout). `rearrange --version`,
// experiment log headers and the Python module's __version__ all say these.
namespace rearrange {

const char* version();
const char* gitCommit();

}  // namespace rearrange
