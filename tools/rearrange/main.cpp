// rearrange: the command-line front end of the testbed.
#include <csignal>
#include <string>

#include "commands.h"
#include "rearrange/common/build_info.h"

int main(int argc, char** argv) {
  using namespace rearrange::cli;
  // A reader that goes away (a FIFO output, a pipe on stdout) is a write error, not a kill.
  std::signal(SIGPIPE, SIG_IGN);
  Commands cli("Tabletop and lattice rearrangement planning: planners, an independent validator,\n"
               "physics execution and experiments.",
               std::string("rearrange ") + rearrange::version() + " (commit " + rearrange::gitCommit() + ")");
  declareCommands(cli);
  return cli.run(argc, argv);
}
