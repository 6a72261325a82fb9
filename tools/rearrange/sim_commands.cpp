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
#include "rearrange/render/evidence.h"
#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/io.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

namespace {

struct SimulateArgs {
  std::string instance, plan, out;
  sim::SimConfig cfg;
  EvidenceArgs evidence;
  PerturbArgs perturb;
};

int simulate(const SimulateArgs& a) {
  sim::SimConfig cfg = a.cfg;
  cfg.perturbation = perturbation(a.perturb, sim::PerturbationFamily::kTabletop);
  cfg.perturbation_seed = a.perturb.seed;
  const tt::Instance inst = tt::readInstanceFile(a.instance);
  const tt::Plan plan = tt::readPlanFile(a.plan);

  // evidence: the recorder lives from the episode's start to its end, inside the episode
  const std::optional<render::EvidenceDef> evidence = evidenceDef(a.evidence);
  std::unique_ptr<render::EvidenceRecorder> recorder;
  std::optional<render::ImageCheck> image_check;
  if (evidence) {
    cfg.observer_period_s = 1.0 / evidence->fps;
    cfg.observer = [&](sim::SimEvent event, int action, const sim::World& world) {
      render::EvidenceSnapshot snap;
      snap.time = world.time();
      for (std::size_t i = 0; i < world.diskCount(); ++i) snap.disks.push_back(world.diskPose(i));
      snap.links = world.robot().linkPoses(world.robotBase(), world.jointPositions());
      if (inst.robot().type == tt::RobotType::kStationary) snap.pedestal_top = world.robotBase().translation();
      switch (event) {
        case sim::SimEvent::kStart:
          recorder = std::make_unique<render::EvidenceRecorder>(inst, cfg.world_scale, world.definition().disk_height,
                                                                world.robot(), *evidence);
          recorder->start(snap);
          break;
        case sim::SimEvent::kStep: recorder->frame(snap); break;
        case sim::SimEvent::kPlaced: recorder->placed(action, snap); break;
        case sim::SimEvent::kEnd: {
          std::vector<Eigen::Vector2d> physics;
          for (const auto& p : snap.disks) physics.push_back(p.translation().head<2>() / cfg.world_scale);
          image_check = recorder->finish(snap, physics, cfg.tolerance_mm);
          break;
        }
      }
    };
  }
  const sim::SimReport report = sim::simulatePlan(inst, plan, cfg);
  Json out = sim::reportToJson(report);
  if (image_check) {
    Json objects = Json::array();
    for (const auto& o : image_check->objects)
      objects.push_back({{"id", o.id},
                         {"seen", o.seen},
                         {"position", {o.position.x(), o.position.y()}},
                         {"goal_error_mm", o.seen ? Json(o.goal_error_mm) : Json(nullptr)},
                         {"disagreement_mm", o.disagreement_mm}});
    out["image_check"] = {{"success", image_check->success},
                          {"max_goal_error_mm", image_check->max_goal_error_mm},
                          {"max_disagreement_mm", image_check->max_disagreement_mm},
                          {"flagged", image_check->flagged},
                          {"px_per_mm", image_check->px_per_mm},
                          {"objects", objects}};
    out["evidence"] = recorder ? recorder->written() : std::vector<std::string>{};
  }
  recorder.reset();
  emit(tt::toText(out), a.out);
  std::cerr << "simulate: " << (report.success ? "success" : "FAILED") << ", " << report.actions.size()
            << " actions, max goal error " << report.max_goal_error_mm << " mm, " << report.failures.size()
            << " failures, " << report.sim_time_s << " s simulated in " << report.wall_time_s << " s";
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
      "  Exit 0 success, 1 execution failed, 2 bad input.",
      [a] { return simulate(*a); });
  positional(c, "INSTANCE", a->instance, "the instance file");
  positional(c, "PLAN", a->plan, "the plan file");
  option(c, "-o", a->out, "REPORT", "write the report here (default: stdout)");
  addSimulateOptions(c, a->cfg);
  addEvidenceOptions(c, a->evidence);
  addPerturbOptions(c, a->perturb, "the seed of the perturbations' draws (with --perturb)");
  c.group(kTabletopGroup);
}

}  // namespace rearrange::cli
