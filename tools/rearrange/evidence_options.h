#pragma once
// The evidence options shared by `simulate` and `lattice simulate`:
//   --render DIR [--width PX] [--height PX] [--fps F] [--speedup X] [--id-resolution PX_PER_MM]
//   [--view perspective|top] [--azimuth DEG] [--elevation DEG] [--distance D] [--fov DEG]
//   [--no-replay]
// and the three-quarter camera's options alone, which `render` takes too; the options of the
// picture commands; and the perturbation options, --perturb FILE [--seed S].
#include <optional>
#include <string>

#include "cli.h"
#include "rearrange/render/evidence.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/sim/executor.h"
#include "rearrange/sim/lattice_executor.h"
#include "rearrange/sim/perturbation.h"

namespace rearrange::cli {

// What --render and its companions were given; def's values before parsing are the defaults.
struct EvidenceArgs {
  std::optional<std::string> directory;  // --render
  std::string view = "perspective";
  bool no_replay = false;  // --no-replay
  std::string gl = "auto";
  render::EvidenceDef def;
};

// Image sides: 16 to render::kMaxImageSide pixels.
CLI::Validator imageSide();

// What the picture commands (render, lattice render) were given: -o FILE.png, --view top or
// perspective, --width, --height (perspective), --plain.
struct PictureArgs {
  std::string out;
  std::string gl = "auto";
  std::string view = "top";
  std::int64_t width = 800, height = 600;
  bool plain = false;
};
void addPictureOptions(CLI::App& app, PictureArgs& args);

// --gl egl|osmesa|auto, the GL back end of every command that renders (gl_context.h): a bad
// value is a usage error naming --gl; a forced back end that does not start exits 2 naming it.
void addGlOption(CLI::App& app, std::string& gl);

// The camera's options, into `view` (whose values are the defaults help shows).
void addCameraOptions(CLI::App& app, render::OrbitView& view);
// --render and the options of its evidence, the camera's included.
void addEvidenceOptions(CLI::App& app, EvidenceArgs& args);

// Empty without --render. Checks what the options cannot check alone (the image's area).
std::optional<render::EvidenceDef> evidenceDef(const EvidenceArgs& args);

// The episode options of simulate and rollout: --tolerance, --world-scale, --disk-height,
// --robot-dynamics.
void addSimulateOptions(CLI::App& app, sim::SimConfig& cfg);
// --robot-dynamics multibody|kinematic (WorldDef::robot_dynamics).
void addRobotDynamicsOption(CLI::App& app, sim::WorldDef& world);
// Those of lattice simulate and lattice rollout: --tolerance, --cell-size, --robot-dynamics.
void addLatticeSimulateOptions(CLI::App& app, sim::LatticeSimConfig& cfg, std::optional<double>& cell_size);

// --perturb FILE and --seed S (perturbation.h): what they were given.
struct PerturbArgs {
  std::optional<std::string> file;
  std::uint64_t seed = 1;
};
// `seed_help` says what the seed seeds (one episode, or the episodes of a rollout).
void addPerturbOptions(CLI::App& app, PerturbArgs& args, const std::string& seed_help);
// The file read strictly for the family; empty without --perturb.
std::optional<sim::Perturbation> perturbation(const PerturbArgs& args, sim::PerturbationFamily family);

// --closed-loop and its options (sim/closed_loop.h); def's values are the defaults.
// --closed-loop and its options, and --faults FILE (fault.h), which applies whatever the loop.
struct ClosedLoopArgs {
  bool enabled = false;
  std::string observe = "pixels";
  std::optional<double> correct_mm;
  sim::ClosedLoopDef def;
  std::optional<std::string> faults;
};
void addClosedLoopOptions(CLI::App& app, ClosedLoopArgs& args);
// Empty without --closed-loop; its options without it are a usage error naming the option.
std::optional<sim::ClosedLoopDef> closedLoop(const ClosedLoopArgs& args, const CLI::App& app);
// The faults of --faults FILE; none without it.
std::vector<sim::Fault> faults(const ClosedLoopArgs& args);

}  // namespace rearrange::cli
