#pragma once
// One simulated episode from a plan to its published report (docs/formats.md: the simulation
// report and the lattice simulation report), shared by `rearrange simulate`, `rearrange lattice
// simulate`, C++ programs and the Python module: run the episode in Bullet, record the evidence
// when a definition is given (the recorder lives from the episode's start to its end), and build
// the JSON report with `image_check` and `evidence` added when evidence was recorded.
#include <optional>

#include "rearrange/common/json_reader.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/render/evidence.h"
#include "rearrange/render/lattice_evidence.h"
#include "rearrange/sim/executor.h"
#include "rearrange/sim/lattice_executor.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::render {

struct TabletopSimulation {
  sim::SimReport report;
  std::optional<ImageCheck> image_check;  // with evidence only
  Json json;                              // the report as `rearrange simulate` writes it
};

struct LatticeSimulation {
  sim::LatticeSimReport report;
  std::optional<LatticeImageCheck> image_check;  // with evidence only
  Json json;  // as `rearrange lattice simulate` writes it; null when report.timed_out
};

// Throw InputError naming the command-line flag (as `rearrange simulate` does) for values out of
// the ranges the commands accept; the simulate functions below check their arguments with them
// before anything is simulated or written.
void checkSimConfig(const sim::SimConfig& config);
void checkLatticeSimConfig(const sim::LatticeSimConfig& config);
void checkEvidenceDef(const EvidenceDef& evidence);  // its camera too
void checkOrbitView(const OrbitView& view);

// With evidence, config.observer records it (an observer given is called as well, at the
// evidence's frame rate). Throws InputError for bad input (above, and the plan's own checks).
// A closed loop that observes pixels renders with evidence->gl, or with `gl` without evidence;
// the report's "gl" says which back end drew the evidence.
TabletopSimulation simulateTabletop(const tabletop::Instance& instance, const tabletop::Plan& plan,
                                    sim::SimConfig config,
                                    const std::optional<EvidenceDef>& evidence,
                                    GlBackend gl = GlBackend::kAuto);
LatticeSimulation simulateLattice(const lattice::Instance& instance, const lattice::Plan& plan,
                                  sim::LatticeSimConfig config,
                                  const std::optional<EvidenceDef>& evidence);

// The lattice evidence defaults of `rearrange lattice simulate`: 2 ID pixels per world
// millimetre, the low three-quarter camera of latticeDefaultView().
EvidenceDef latticeEvidenceDefaults();

Json imageCheckToJson(const ImageCheck& check);
Json imageCheckToJson(const LatticeImageCheck& check);

}  // namespace rearrange::render
