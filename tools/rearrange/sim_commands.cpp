// simulate: executes a tabletop plan in Bullet with the instance's robot and reports where the
// objects end up (sim/executor.h).
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <optional>

#include "cli.h"
#include "evidence_options.h"
#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/render/simulation_report.h"
#include "rearrange/tabletop/io.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

namespace {

struct SimulateArgs {
  std::string instance, plan, out;
  sim::SimConfig cfg;
  EvidenceArgs evidence;
  PerturbArgs perturb;
  ClosedLoopArgs closed_loop;
  const CLI::App* app = nullptr;
};

int simulate(const SimulateArgs& a) {
  sim::SimConfig cfg = a.cfg;
  cfg.closed_loop = closedLoop(a.closed_loop, *a.app);
  cfg.faults = faults(a.closed_loop);
  cfg.perturbation = perturbation(a.perturb, sim::PerturbationFamily::kTabletop);
  cfg.perturbation_seed = a.perturb.seed;
  const tt::Instance inst = tt::readInstanceFile(a.instance);
  const tt::Plan plan = tt::readPlanFile(a.plan);

  const std::optional<render::EvidenceDef> evidence = evidenceDef(a.evidence);
  const render::TabletopSimulation simulation = render::simulateTabletop(inst, plan, cfg, evidence, render::parseGlBackend(a.evidence.gl));
  const sim::SimReport& report = simulation.report;
  const std::optional<render::ImageCheck>& image_check = simulation.image_check;
  emit(tt::toText(simulation.json), a.out);
  std::cerr << "simulate: " << (report.success ? "success" : "FAILED") << ", " << report.actions.size()
            << " actions, max goal error " << report.max_goal_error_mm << " mm, " << report.failures.size()
            << " failures";
  if (report.observed_by)
    std::cerr << ", " << report.corrections.size() << " corrections, " << report.replans.size() << " re-plans";
  std::cerr << ", " << report.sim_time_s << " s simulated in " << report.wall_time_s << " s";
  if (image_check)
    std::cerr << "; from pixels: " << (image_check->success ? "success" : "FAILED") << ", max goal error "
              << image_check->max_goal_error_mm << " mm, max disagreement with physics "
              << image_check->max_disagreement_mm << " mm" << (image_check->flagged.empty() ? "" : " (FLAGGED)");
  std::cerr << "\n";
  return report.success ? 0 : 1;
}

}  // namespace

void declareSimulateCommand(Commands& cli) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App& c = cli.add(
      cli.root(), "simulate", "execute a plan in Bullet with the instance's robot; a JSON report",
      "  Executes PLAN with the instance's robot (stationary: KUKA KR5 arm at the middle of the\n"
      "  y = 0 side; mobile: the KR5 on a base driving around the table) in a fresh Bullet world\n"
      "  and writes a JSON report: success, max_goal_error_mm, objects, ee_path_m, base_path_m,\n"
      "  model_travel, sim_time_s, wall_time_s, failures. Lengths are instance units.\n"
      "  --render DIR writes start.png, goal.png, place_NNN.png after every place, final.png and\n"
      "  animation.gif, and adds image_check to the report: every object located from an ID render\n"
      "  (unlit unique colours, orthographic, robot hidden), its goal error and its disagreement with\n"
      "  the physics position (flagged above 1 mm); --id-resolution is in pixels per instance mm.\n"
      "  --perturb FILE perturbs the episode (start poses, grasp misses, base stops, observation\n"
      "  noise, friction, mass), drawn from --seed; the report's perturbation says what was drawn.\n"
      "  --closed-loop looks at the table before the first action and after every place (--observe\n"
      "  pixels: an overhead ID render with the arm in it; physics: the true poses), picks objects\n"
      "  where it sees them, shifts the tool before each release by the held object's observed error,\n"
      "  re-grasps objects seen more than --correct-mm off their goals, and re-plans with\n"
      "  --replan-planner when an object blocks a place or an action fails; the report gains\n"
      "  closed_loop, corrections and replans. --faults FILE provokes pushes and drops (docs/formats.md).\n"
      "  Exit 0 success, 1 execution failed, 2 bad input.",
      [a] { return simulate(*a); });
  positional(c, "INSTANCE", a->instance, "the instance file");
  positional(c, "PLAN", a->plan, "the plan file");
  option(c, "-o", a->out, "REPORT", "write the report here (default: stdout)");
  addSimulateOptions(c, a->cfg);
  addEvidenceOptions(c, a->evidence);
  addPerturbOptions(c, a->perturb, "the seed of the perturbations' draws (with --perturb)");
  addClosedLoopOptions(c, a->closed_loop);
  a->app = &c;
  c.group(kTabletopGroup);
}

}  // namespace rearrange::cli
