// A planner of one's own beside the built-in ones, through the installed package:
//   compare_with_trlb SPEC LOG
// registers greedy-buffer, runs the sweep SPEC (greedy-buffer beside TRLB) into LOG with the
// testbed's runner (forked runs, validator re-check, resumable log), prints each planner's
// success and mean cost from the log, then plans one instance of the sweep's kind with
// greedy-buffer and executes the plan in Bullet with the KR5. Exit 0 when every run's plan was
// valid and the execution reached every goal.
#include <cstdio>
#include <exception>
#include <map>

#include "greedy_buffer.h"
#include "rearrange/bench/log.h"
#include "rearrange/bench/sweep.h"
#include "rearrange/common/input_error.h"
#include "rearrange/sim/executor.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/validator.h"

namespace bench = rearrange::bench;
namespace tt = rearrange::tabletop;

namespace {

struct Tally {
  int runs = 0, valid = 0;
  double cost = 0;
};

int run(const char* spec_path, const char* log_path) {
  example::registerGreedyBuffer();
  const bench::Spec spec = bench::readSpec(spec_path, "");
  bench::SweepDef def;
  def.spec_path = spec_path;
  def.log_path = log_path;
  const bench::SweepResult sweep = bench::runSweep(spec, def);
  std::printf("sweep: %zu runs (%zu resumed, %zu run now, %zu failed)\n", sweep.runs_in_shard, sweep.resumed,
              sweep.ran, sweep.failed);

  std::map<std::string, Tally> by_planner;
  for (const rearrange::Json& row : bench::readLog(log_path).rows) {
    Tally& t = by_planner[row["planner"].get<std::string>()];
    ++t.runs;
    if (row.value("valid", false)) ++t.valid, t.cost += row["cost"].get<double>();
  }
  for (const auto& [label, t] : by_planner)
    std::printf("%-8s %d/%d valid, mean cost %.4f\n", label.c_str(), t.valid, t.runs,
                t.valid > 0 ? t.cost / t.valid : 0.0);

  tt::GeneratorDef gen;
  gen.objects = 6;
  gen.density = 0.2;
  rearrange::Rng rng(11);
  const tt::Instance inst = tt::generateInstance(gen, rng);
  const tt::Plan plan = tt::tabletopPlanners().create("greedy-buffer", {})->solve(
      inst, rearrange::Termination::timeLimit(5), rng);
  const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
  const rearrange::sim::SimReport report = rearrange::sim::simulatePlan(inst, plan);
  std::printf("greedy-buffer on 6 objects: %zu actions, cost %.4f (validator %.4f, %s); executed: %s, max goal "
              "error %.3f mm\n",
              plan.actions.size(), plan.cost.total, v.cost.total, v.valid ? "valid" : v.reason.c_str(),
              report.success ? "success" : "FAILED", report.max_goal_error_mm);
  return sweep.exitCode() == 0 && v.valid && report.success ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: compare_with_trlb SPEC LOG\n");
    return 2;
  }
  try {
    return run(argv[1], argv[2]);
  } catch (const rearrange::InputError& e) {
    std::fprintf(stderr, "compare_with_trlb: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_with_trlb: internal error: %s\n", e.what());
    return 3;
  }
}
