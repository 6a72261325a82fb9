#pragma once
// The rearrange subcommands, each declared into the command tree (cli.h) with its options and
// the action that runs it. Exit codes: 0 success, 1 a negative outcome (invalid plan, no plan
// within the limit), 2 bad input or usage (InputError, reported by Commands::run).
#include <string>

#include "cli.h"

namespace rearrange::cli {

// Every subcommand, in the order `rearrange --help` lists them, and the root's help.
void declareCommands(Commands& cli);

void declareTabletopCommands(Commands& cli);  // generate, import-trlb, validate, info, plan, stands
void declareRenderCommand(Commands& cli);     // pictures (sim/render)
void declareSimulateCommand(Commands& cli);   // physics execution (sim/)
void declareRolloutCommand(Commands& cli);    // plan once, K perturbed episodes (sim/rollout.h)
void declareLatticeCommands(Commands& cli);   // lattice generate | validate | plan | analyze | simulate | render
void declareLatticeSimulateCommand(Commands& cli, CLI::App& lattice);  // lattice simulate (sim/)
void declareLatticeRolloutCommand(Commands& cli, CLI::App& lattice);   // lattice rollout
void declareLatticeRenderCommand(Commands& cli, CLI::App& lattice);    // lattice render (sim/render)
void declareBenchCommands(Commands& cli);     // experiment specs -> JSON Lines logs; bench merge

// The groups of subcommands in `rearrange --help`.
extern const char* const kTabletopGroup;
extern const char* const kLatticeGroup;
extern const char* const kExperimentsGroup;

// Writes text to `path` (as rearrange::OutputFile: never destroying what is there), or to
// stdout when path is empty or "-".
void emit(const std::string& text, const std::string& path);

}  // namespace rearrange::cli
