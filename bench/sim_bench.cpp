// Physics execution speed and accuracy: real-time factor (simulated / wall time), simulated time
// per action, executed-to-model travel ratio and goal errors, for both robots, on the scripted
// swap4 scene and on a 20-object plan (generated n = 20, D = 0.3, seed 1, planned by TRLB); every
// episode with each robot dynamics (multibody, the default, then kinematic: world.h).
// Plain program: prints a table. Issue 4's goal: >= 50x real time for 20 objects, stationary.
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "raw_bullet_reference.h"
#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/sim/executor.h"
#include "rearrange/sim/lattice_executor.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"

namespace tt = rearrange::tabletop;
namespace sim = rearrange::sim;

namespace {

tt::Instance withRobot(const tt::Instance& inst, tt::RobotType type) {
  tt::InstanceDef def = inst.definition();
  def.robot.type = type;
  return tt::Instance::create(def);
}

struct Split {
  std::string name, mode;
  sim::SimReport report;
  double raw_s;
};
std::vector<Split> splits;

const char* modeName(sim::RobotDynamics d) { return sim::robotDynamicsName(d); }

void row(const char* scene, const tt::Instance& inst, const tt::Plan& plan,
         sim::RobotDynamics dynamics) {
  sim::SimConfig cfg;
  cfg.world.robot_dynamics = dynamics;
  const sim::SimReport r = sim::simulatePlan(inst, plan, cfg);
  double longest = 0;
  for (const auto& a : r.actions) longest = std::max(longest, a.sim_time_s);
  const double travel = inst.robot().type == tt::RobotType::kMobile ? r.base_path : r.ee_path;
  std::printf(
      "%-8s %-10s %-9s %3zu %3s %8.2f %8.3f %7.1f %7.1f %8.2f %8.2f %7.3f %9.3f %9.3f %zu\n", scene,
      r.robot.c_str(), modeName(dynamics), r.actions.size(), r.success ? "yes" : "no", r.sim_time_s,
      r.wall_time_s, r.sim_time_s / r.wall_time_s,
      r.steps > 0 ? r.wall_time_s / r.steps * 1e6 : 0.0,
      r.actions.empty() ? 0.0 : r.sim_time_s / r.actions.size(), longest,
      r.model_travel > 0 ? travel / r.model_travel : 0.0, r.max_goal_error_mm,
      r.median_goal_error_mm, r.failures.size());
  splits.push_back({std::string(scene) + " " + r.robot, modeName(dynamics), r,
                    rearrange::bench_support::rawBulletSeconds(inst, r.world_scale, r.steps)});
}

// Where each episode's wall time went, beside Bullet alone on the same scene (no robot, as many
// steps), measured right after the episode.
void printSplits() {
  std::printf("\n# wall time split (s): physics = World::step, motion = IK and trajectories, monitoring = per-step\n"
              "# checks, other = the rest; raw = Bullet alone on the same table and disks, same steps; episode / raw\n");
  std::printf("%-18s %-9s %8s %8s %8s %10s %8s %8s %9s %8s %8s\n", "episode", "mode", "wall_s",
              "physics", "motion", "monitoring", "other", "rtf", "raw_s", "raw_rtf", "ratio");
  for (const Split& s : splits) {
    const sim::SimTiming& t = s.report.timing;
    const double other = s.report.wall_time_s - t.physics_s - t.motion_s - t.monitoring_s - t.observers_s;
    std::printf("%-18s %-9s %8.3f %8.3f %8.3f %10.3f %8.3f %8.1f %9.3f %8.1f %8.2f\n",
                s.name.c_str(), s.mode.c_str(), s.report.wall_time_s, t.physics_s, t.motion_s,
                t.monitoring_s, other, s.report.sim_time_s / s.report.wall_time_s, s.raw_s,
                s.report.sim_time_s / s.raw_s, s.report.wall_time_s / s.raw_s);
  }
}

// Lattice rollout: the KR5 with k + 1 cups over the tray; per-operation simulated time.
void latticeRow(const char* scene, const rearrange::lattice::Instance& inst,
                const rearrange::lattice::Plan& plan, sim::RobotDynamics dynamics) {
  sim::LatticeSimConfig cfg;
  cfg.world.robot_dynamics = dynamics;
  const sim::LatticeSimReport r = sim::simulateLatticePlan(inst, plan, cfg);
  double longest = 0;
  int correct = 0;
  for (const auto& o : r.operations) longest = std::max(longest, o.sim_time_s);
  for (const auto& c : r.cells) correct += c.correct ? 1 : 0;
  std::printf("%-14s %dx%d k=%d %-9s %3zu %3s %8.2f %8.3f %7.1f %8.2f %8.2f %3d/%-3zu %9.3f %zu\n",
              scene, inst.rows(), inst.cols(), inst.buffers(), modeName(dynamics),
              r.operations.size(), r.success ? "yes" : "no", r.sim_time_s, r.wall_time_s,
              r.sim_time_s / r.wall_time_s,
              r.operations.empty() ? 0.0 : r.sim_time_s / r.operations.size(), longest, correct,
              r.cells.size(), r.max_position_error_mm, r.failures.size());
}

}  // namespace

int main() {
  const std::string scenes = REARRANGE_SCENES;
  const tt::Instance swap = tt::readInstanceFile(scenes + "/swap4.json");
  const tt::Plan swap_plan = tt::readPlanFile(scenes + "/swap4.plan.json");

  tt::GeneratorDef def;
  def.objects = 20;
  def.density = 0.3;
  rearrange::Rng rng(1);
  const tt::Instance gen = tt::generateInstance(def, rng);
  auto planner = tt::tabletopPlanners().create("trlb", {});
  rearrange::Rng prng(1);
  const tt::Plan gen_plan = planner->solve(gen, rearrange::Termination::timeLimit(10.0), prng);

  std::printf("# sim_bench: Bullet double precision, 1/240 s steps, world scale 0.4; one episode per row\n");
  std::printf("# rtf = simulated / wall time; travel ratio = executed (tool or base) / cost-model travel\n");
  std::printf("# us/step = wall time per 1/240 s step; s/action, max_act = mean and longest simulated time of an\n"
              "# action; hardware threads: %u (wall times grow when other work shares them)\n",
              std::thread::hardware_concurrency());
  std::printf("%-8s %-10s %-9s %3s %3s %8s %8s %7s %7s %8s %8s %7s %9s %9s %s\n", "scene", "robot",
              "mode", "n", "ok", "sim_s", "wall_s", "rtf", "us/step", "s/action", "max_act",
              "travel", "max_mm", "median_mm", "failures");
  const sim::RobotDynamics modes[] = {sim::RobotDynamics::kMultibody,
                                      sim::RobotDynamics::kKinematic};
  for (tt::RobotType type : {tt::RobotType::kStationary, tt::RobotType::kMobile}) {
    for (sim::RobotDynamics mode : modes) row("swap4", withRobot(swap, type), swap_plan, mode);
    if (gen_plan.status == tt::SolveStatus::kSolved)
      for (sim::RobotDynamics mode : modes) row("gen20", withRobot(gen, type), gen_plan, mode);
    else
      std::printf("gen20: no TRLB plan (%s)\n", tt::solveStatusName(gen_plan.status));
  }
  printSplits();

  namespace lat = rearrange::lattice;
  std::printf("\n# lattice rollouts: KR5 + k + 1 suction cups, cells of min(5 cm, 0.4 m / max(R, C))\n");
  std::printf("%-14s %-7s %-9s %3s %3s %8s %8s %7s %8s %8s %7s %9s %s\n", "scene", "shape", "mode",
              "ops", "ok", "sim_s", "wall_s", "rtf", "s/op", "max_op", "cells", "max_mm",
              "failures");
  const lat::Instance fig3 = lat::readInstanceFile(scenes + "/lattice/fig3-1x8.json");
  const lat::Plan fig3_plan = lat::readPlanFile(scenes + "/lattice/fig3-1x8.plan.json");
  for (sim::RobotDynamics mode : modes) latticeRow("fig3-1x8", fig3, fig3_plan, mode);
  const lat::Instance ref = lat::readInstanceFile(scenes + "/lattice/ref-4x4.json");
  for (const char* name : {"single", "dp"}) {
    rearrange::Rng lrng(1);
    const lat::Plan p = lat::latticePlanners().create(name, {})->solve(ref, rearrange::Termination::timeLimit(10.0), lrng);
    for (sim::RobotDynamics mode : modes)
      latticeRow((std::string("ref-4x4.") + name).c_str(), ref, p, mode);
  }
  return 0;
}
