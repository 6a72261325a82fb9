// Lattice subcommands: generate, validate, plan, analyze.
#include <iostream>

#include "commands.h"
#include "rearrange/common/input_error.h"

namespace rearrange::cli {

int latticeCommand(const ArgList& args) {
  (void)args;
  throw InputError("lattice: not available yet");
}

}  // namespace rearrange::cli
