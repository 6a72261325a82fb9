// rearrange: the command-line front end of the testbed.
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "commands.h"
#include "rearrange/common/build_info.h"
#include "rearrange/common/file_io.h"
#include "rearrange/common/input_error.h"


namespace rearrange::cli {

void emit(const std::string& text, const std::string& path) {
  if (path.empty() || path == "-") {
    std::cout << text << std::flush;
    if (!std::cout) throw rearrange::InputError("stdout: cannot write");
  } else {
    writeOutputFile(path, text);
  }
}

}  // namespace rearrange::cli

namespace {

constexpr const char* kUsage = R"(usage: rearrange COMMAND [ARGS] [--help]

Tabletop rearrangement (disks on a table):
  generate     --objects N --density D [--table W,H] [--robot stationary|mobile] [--seed S] [-o FILE]
  import-trlb  START.json GOAL.json [--scale S] [--robot stationary|mobile] [-o FILE]
  validate     INSTANCE PLAN
  info         INSTANCE [PLAN] [--summary]
  render       INSTANCE [PLAN] -o FILE.png [--view top|perspective] [--plain]
  simulate     INSTANCE PLAN [-o REPORT] [--tolerance MM] [--render DIR]
  plan         INSTANCE --planner NAME|list [--time-limit SEC] [--iterations N] [--seed S]
               [--option K=V]... [-o PLAN]
  plan         INSTANCE --command "PROGRAM ARGS" [--time-limit SEC] [--seed S] [-o PLAN]

Lattice rearrangement with pick-n-swaps and k buffers:
  lattice generate | validate | plan | analyze | simulate   (rearrange lattice --help)

Experiments (scenes/experiments/*.json):
  bench        SPEC [--size NAME] [-o LOG] [--shard I/N] [--check];  bench merge LOG... -o OUT

Every command has --help with all of its options.
Exit codes: 0 success, 1 invalid plan or no plan within the limit, 2 bad input or usage,
130 interrupted (Ctrl-C). rearrange --version prints the version and the commit built from.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace rearrange::cli;
  // A reader that goes away (a FIFO output, a pipe on stdout) is a write error, not a kill.
  std::signal(SIGPIPE, SIG_IGN);
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  const ArgList args(argv + 2, argv + argc);
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (cmd == "--version") {
      std::cout << "rearrange " << rearrange::version() << " (commit " << rearrange::gitCommit() << ")\n";
      return 0;
    }
    if (cmd == "generate") return generateCommand(args);
    if (cmd == "import-trlb") return importTrlbCommand(args);
    if (cmd == "validate") return validateCommand(args);
    if (cmd == "plan") return planCommand(args);
    if (cmd == "info") return infoCommand(args);
    if (cmd == "render") return renderCommand(args);
    if (cmd == "simulate") return simulateCommand(args);
    if (cmd == "lattice") return latticeCommand(args);
    if (cmd == "bench") return benchCommand(args);
    std::cerr << "rearrange: unknown command '" << cmd << "'\n" << kUsage;
    return 2;
  } catch (const rearrange::InputError& e) {
    std::cerr << "rearrange " << cmd << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rearrange " << cmd << ": internal error: " << e.what() << "\n";
    return 3;
  }
}
