#pragma once
// The rearrange subcommands. Each takes the arguments after its name and returns the exit
// code: 0 success, 1 a negative outcome (invalid plan, no plan within the limit), 2 bad input
// or usage (InputError, reported by main()).
#include <string>
#include <vector>

namespace rearrange::cli {

using ArgList = std::vector<std::string>;

int generateCommand(const ArgList& args);
int importTrlbCommand(const ArgList& args);
int validateCommand(const ArgList& args);
int planCommand(const ArgList& args);
int infoCommand(const ArgList& args);
int renderCommand(const ArgList& args);  // pictures (sim/render)
int simulateCommand(const ArgList& args);  // physics execution (sim/)
int latticeCommand(const ArgList& args);  // lattice generate | validate | plan | analyze
int latticeSimulateCommand(const ArgList& args);  // lattice simulate (sim/)
int benchCommand(const ArgList& args);    // experiment specs -> JSON Lines logs; bench merge

// Writes text to `path` (as rearrange::OutputFile: never destroying what is there), or to
// stdout when path is empty or "-".
void emit(const std::string& text, const std::string& path);

}  // namespace rearrange::cli
