// lattice simulate: executes a lattice plan in Bullet with the KR5 arm and the k-buffer cup
// tool, and reports per cell which object really ends up there (sim/lattice_executor.h).
#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli.h"
#include "evidence_options.h"
#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/lattice/io.h"
#include "rearrange/render/simulation_report.h"

namespace rearrange::cli {
namespace lat = rearrange::lattice;

namespace {

struct LatticeSimulateArgs {
  std::string instance, plan, out;
  sim::LatticeSimConfig cfg;
  std::optional<double> cell_size;
  EvidenceArgs evidence;
  PerturbArgs perturb;
};

int latticeSimulate(const LatticeSimulateArgs& a) {
  sim::LatticeSimConfig cfg = a.cfg;
  cfg.cell_size = a.cell_size.value_or(0.0);
  cfg.perturbation = perturbation(a.perturb, sim::PerturbationFamily::kLattice);
  cfg.perturbation_seed = a.perturb.seed;
  const lat::Instance inst = lat::readInstanceFile(a.instance);
  const lat::Plan plan = lat::readPlanFile(a.plan);

  const std::optional<render::EvidenceDef> evidence = evidenceDef(a.evidence);
  const render::LatticeSimulation simulation = render::simulateLattice(inst, plan, cfg, evidence);
  const sim::LatticeSimReport& report = simulation.report;
  const std::optional<render::LatticeImageCheck>& image_check = simulation.image_check;
  if (report.timed_out) {
    std::cerr << "lattice simulate: stopped after " << report.operations.size() << " of "
              << plan.operations.size() << " operations: the time limit of " << cfg.time_limit_s
              << " s (--time-limit) ran out; no report written\n";
    return 1;
  }
  emit(lat::toText(simulation.json), a.out);
  int correct = 0;
  for (const auto& c : report.cells) correct += c.correct ? 1 : 0;
  std::cerr << "lattice simulate: " << (report.success ? "success" : "FAILED") << ", " << report.operations.size()
            << " operations, " << correct << "/" << report.cells.size() << " cells correct, max position error "
            << report.max_position_error_mm << " mm, " << report.failures.size() << " failures, " << report.sim_time_s
            << " s simulated in " << report.wall_time_s << " s";
  if (image_check)
    std::cerr << "; from pixels: " << (image_check->success ? "success" : "FAILED") << ", max disagreement "
              << image_check->max_disagreement_mm << " mm" << (image_check->flagged.empty() ? "" : " (FLAGGED)");
  std::cerr << "\n";
  return report.success ? 0 : 1;
}

}  // namespace

void declareLatticeSimulateCommand(Commands& cli, CLI::App& lattice) {
  auto a = std::make_shared<LatticeSimulateArgs>();
  a->cfg.time_limit_s = 600;
  a->evidence.def.id_px_per_mm = 2.0;
  a->evidence.def.camera = render::latticeDefaultView();
  CLI::App& c = cli.add(
      lattice, "simulate", "execute a lattice plan in Bullet with the KR5 and the k-buffer cup tool",
      "  Executes PLAN in a fresh Bullet world: a tray of rows x cols cells with low walls, one\n"
      "  cylinder per cell, and the KUKA KR5 at the middle of the tray's y = 0 side carrying k + 1\n"
      "  suction cups in a ring (k buffers and the swap slot), each lowered on its own stroke.\n"
      "  Writes a JSON report: success, cells (expected, found, position_error_mm, correct),\n"
      "  operations (cups used, sim_time_s), failures (operation, kind, message), sim_time_s,\n"
      "  wall_time_s. When --time-limit runs out nothing is written and the exit code is 1.\n"
      "  --render DIR writes start.png, goal.png, op_NNN.png after every operation, final.png and\n"
      "  animation.gif (animation.mp4 with ffmpeg), and adds image_check: the object in every cell\n"
      "  located from an ID render beside the physics answer, disagreements above 1 mm flagged.\n"
      "  --id-resolution is in pixels per world mm.\n"
      "  --perturb FILE perturbs the episode (grasp_offset_mm, observation_mm; world mm), drawn\n"
      "  from --seed; the report's perturbation says what was drawn.\n"
      "  Exit 0 success, 1 execution failed or out of time, 2 bad input.",
      [a] { return latticeSimulate(*a); });
  positional(c, "INSTANCE", a->instance, "the instance file");
  positional(c, "PLAN", a->plan, "the plan file");
  option(c, "-o", a->out, "REPORT", "write the report here (default: stdout)");
  addLatticeSimulateOptions(c, a->cfg, a->cell_size);
  option(c, "--time-limit", a->cfg.time_limit_s, "SEC", "seconds of wall clock for the whole run")
      ->check(positive());
  addEvidenceOptions(c, a->evidence);
  addPerturbOptions(c, a->perturb, "the seed of the perturbations' draws (with --perturb)");
}

}  // namespace rearrange::cli
