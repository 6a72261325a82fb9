#include "commands.h"

#include <iostream>

#include "rearrange/common/file_io.h"
#include "rearrange/common/input_error.h"

namespace rearrange::cli {

const char* const kTabletopGroup = "Tabletop rearrangement (disks on a table)";
const char* const kLatticeGroup = "Lattice rearrangement with pick-n-swaps and k buffers";
const char* const kExperimentsGroup = "Experiments (scenes/experiments/*.json)";

void declareCommands(Commands& cli) {
  cli.root().footer(
      "Every command has --help with all of its options.\n"
      "Exit codes: 0 success, 1 invalid plan or no plan within the limit, 2 bad input or usage,\n"
      "130 interrupted (Ctrl-C).");
  declareTabletopCommands(cli);
  declareRenderCommand(cli);
  declareSimulateCommand(cli);
  declareRolloutCommand(cli);
  declareLatticeCommands(cli);
  declareBenchCommands(cli);
}

void emit(const std::string& text, const std::string& path) {
  if (path.empty() || path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw InputError("stdout: cannot write");
  } else {
    writeOutputFile(path, text);
  }
}

}  // namespace rearrange::cli
