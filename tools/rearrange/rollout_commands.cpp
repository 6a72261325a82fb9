// rollout and lattice rollout: plan once through the family's registry (the validator re-checks
// the plan), then execute it in K perturbed episodes, each in its own process, J at a time
// (sim/rollout.h); a summary, and optionally every episode's report as JSON Lines.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli.h"
#include "commands.h"
#include "evidence_options.h"
#include "plan_request.h"
#include "rearrange/common/file_io.h"
#include "rearrange/common/input_error.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/validator.h"
#include "rearrange/render/pixel_observer.h"
#include "rearrange/render/simulation_report.h"
#include "rearrange/sim/rollout.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;
namespace lat = rearrange::lattice;

namespace {

struct RolloutArgs {
  PlanArgs plan;  // INSTANCE, --planner, --time-limit, --iterations, --seed, --option
  int episodes = 10;
  int jobs = 1;
  std::string out;
  std::optional<std::string> episodes_log;
  std::optional<std::string> perturb;
  sim::SimConfig cfg;
  sim::LatticeSimConfig lattice_cfg;
  std::optional<double> cell_size;
  ClosedLoopArgs closed_loop;
  EvidenceArgs evidence;  // --render DIR: every episode's evidence in DIR/episode_NNN
  const CLI::App* app = nullptr;
};

// The evidence of episode k: in DIR/episode_NNN.
render::EvidenceDef episodeEvidence(const render::EvidenceDef& def, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "episode_%03d", k);
  render::EvidenceDef e = def;
  e.directory = (std::filesystem::path(def.directory) / name).string();
  return e;
}

// Progress on stderr when it is a terminal: one line, rewritten.
std::function<void(int, int, int)> progressLine(const std::string& name) {
  if (!::isatty(2)) return {};
  return [name](int done, int total, int successes) {
    std::cerr << "\r" << name << ": " << done << "/" << total << " episodes, " << successes << " successes"
              << (done == total ? "\n" : "") << std::flush;
  };
}

// Plans, re-checks, rolls out and writes: the parts both families share. `plan_once` returns
// the plan's status line and whether it is a valid solved plan; `roll` runs the episodes.
int rollout(const RolloutArgs& a, const std::string& name, const std::string& family, const std::string& error_key,
            const std::function<bool(const PlanRequest&)>& plan_once,
            const std::function<std::vector<Json>(const sim::RolloutDef&)>& roll) {
  const PlanRequest req = readPlanRequest(a.plan);
  if (a.episodes_log) {
    if (*a.episodes_log == a.out) throw InputError("--episodes-log: is also -o (" + a.out + ")");
    std::vector<std::string> inputs{req.instance_path};
    if (a.perturb) inputs.push_back(*a.perturb);
    refuseOutputOverInput("--episodes-log", *a.episodes_log, inputs);
  }
  {
    const InterruptGuard ctrl_c;
    if (!plan_once(req)) return planExitCode(req.planner, false);
  }
  sim::RolloutDef def;
  def.episodes = a.episodes;
  def.jobs = a.jobs;
  def.seed = req.seed;
  def.progress = progressLine(name);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Json> reports = roll(def);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Json summary = sim::rolloutSummary(reports, family, error_key, wall);
  summary["planner"] = req.planner;
  summary["seed"] = req.seed;
  if (a.episodes_log) {
    std::string lines;
    for (const Json& r : reports) lines += r.dump() + "\n";
    writeOutputFile(*a.episodes_log, lines);
  }
  emit(summary.dump(2) + "\n", a.out);
  std::cerr << name << ": " << summary["successes"] << "/" << summary["episodes"] << " episodes succeeded, "
            << error_key << " p50 " << summary[error_key]["p50"] << ", p95 " << summary[error_key]["p95"]
            << ", max " << summary[error_key]["max"] << ", in " << wall << " s\n";
  return 0;
}

// Plans the instance at req once with the family's registry and re-checks the plan with its
// validator: false (said on stderr) unless solved and valid. `validate` gives the validation.
template <typename InstanceT, typename PlanT, typename RegistryT, typename ValidateT>
bool planOnce(const PlanRequest& req, const std::vector<std::string>& options, const RegistryT& registry,
              const InstanceT& inst, std::optional<PlanT>& plan, const ValidateT& validate) {
  auto planner = registry.create(req.planner, options);
  Rng rng(req.seed);
  plan = planner->solve(inst, req.termination, rng);
  if (plan->status != SolveStatus::kSolved) {
    std::cerr << req.planner << ": " << solveStatusName(plan->status) << ": no plan to roll out\n";
    return false;
  }
  const auto v = validate(inst, *plan);
  if (!v.valid) {
    std::cerr << req.planner << ": the validator rejects the plan: " << v.reason << "\n";
    return false;
  }
  std::cerr << req.planner << ": solved, cost " << plan->cost.total << ", re-checked by the validator\n";
  return true;
}

void declareCommonOptions(CLI::App& c, RolloutArgs& a) {
  positional(c, "INSTANCE", a.plan.instance, "the instance file");
  option(c, "--planner", a.plan.planner, "NAME", "the planner that plans once (plan --planner list)");
  option(c, "--time-limit", a.plan.time_limit, "SEC", "the planner's limit in seconds of wall clock")
      ->check(positive());
  option(c, "--iterations", a.plan.iterations, "N", "stop the planner after N iterations")
      ->check(positiveInteger())
      ->default_str("none");
  option(c, "--option", a.plan.options, "NAME=VALUE", "a typed option of the planner (repeatable)");
  option(c, "--seed", a.plan.seed, "S", "seeds the planner, and episode k with deriveSeed(S, k)");
  option(c, "--episodes", a.episodes, "K", "how many episodes")->check(positiveInteger());
  option(c, "--jobs", a.jobs, "J", "episodes at a time, each in its own process")->check(positiveInteger());
  option(c, "-o", a.out, "SUMMARY", "write the summary here (default: stdout)");
  option(c, "--episodes-log", a.episodes_log, "LOG", "write every episode's report here, one JSON per line");
  option(c, "--perturb", a.perturb, "FILE", "perturb every episode as this JSON file says");
}

const char* const kSummaryHelp =
    "  Writes a JSON summary: episodes, successes, success_rate, %s as {p50, p95,\n"
    "  max}, episode_errors, sim_time_s (summed), wall_time_s; --episodes-log writes each\n"
    "  episode's report (with episode and seed) as one line. Same seed, same bytes whatever --jobs\n"
    "  is (wall_time_s aside). Exit 0 when the rollout ran (whatever its success rate), 1 when the\n"
    "  planner found no valid plan, 2 bad input.";

std::string summaryHelp(const std::string& error_key) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, kSummaryHelp, error_key.c_str());
  return buffer;
}

}  // namespace

void declareRolloutCommand(Commands& cli) {
  auto a = std::make_shared<RolloutArgs>();
  CLI::App& c = cli.add(
      cli.root(), "rollout", "plan once, then execute the plan in K perturbed episodes; statistics",
      "  Plans INSTANCE once with --planner (re-checked by the validator), then executes the plan\n"
      "  as simulate does in K episodes, each with its own perturbation seed deriveSeed(S, k).\n" +
          summaryHelp("max_goal_error_mm"),
      [a] {
        std::optional<tt::Instance> inst;
        std::optional<tt::Plan> plan;
        sim::SimConfig cfg = a->cfg;
        cfg.closed_loop = closedLoop(a->closed_loop, *a->app);
        cfg.faults = faults(a->closed_loop);
        render::checkSimConfig(cfg);
        const std::optional<render::EvidenceDef> evidence = evidenceDef(a->evidence);
        if (evidence) render::checkEvidenceDef(*evidence);
        if (a->perturb) cfg.perturbation = sim::readPerturbationFile(*a->perturb, sim::PerturbationFamily::kTabletop);
        return rollout(
            *a, "rollout", "tabletop", "max_goal_error_mm",
            [&](const PlanRequest& req) {
              inst = tt::readInstanceFile(req.instance_path);
              return planOnce(req, a->plan.options, tt::tabletopPlanners(), *inst, plan,
                              [](const tt::Instance& i, const tt::Plan& p) { return tt::validatePlan(i, p.actions); });
            },
            [&](const sim::RolloutDef& def) {
              if (evidence)
                return sim::runEpisodes(def, [&](int k, std::uint64_t seed) {
                  sim::SimConfig c = cfg;
                  c.perturbation_seed = seed;
                  return render::simulateTabletop(*inst, *plan, c, episodeEvidence(*evidence, k)).json;
                });
              // each episode's process makes its own renderer on its first look
              render::usePixelEyes(cfg, *inst, 1.0, render::parseGlBackend(a->evidence.gl));
              return sim::rolloutTabletop(*inst, *plan, cfg, def);
            });
      });
  declareCommonOptions(c, *a);
  addSimulateOptions(c, a->cfg);
  addClosedLoopOptions(c, a->closed_loop);
  addEvidenceOptions(c, a->evidence);
  a->app = &c;
  c.group(kTabletopGroup);
}

void declareLatticeRolloutCommand(Commands& cli, CLI::App& lattice) {
  auto a = std::make_shared<RolloutArgs>();
  a->lattice_cfg.time_limit_s = 600;
  CLI::App& c = cli.add(
      lattice, "rollout", "plan once, then execute the lattice plan in K perturbed episodes; statistics",
      "  Plans INSTANCE once with --planner (re-checked by the validator), then executes the plan\n"
      "  as lattice simulate does in K episodes, each with its own perturbation seed\n"
      "  deriveSeed(S, k); --time-limit of the episodes is --episode-time-limit.\n" +
          summaryHelp("max_position_error_mm"),
      [a] {
        std::optional<lat::Instance> inst;
        std::optional<lat::Plan> plan;
        sim::LatticeSimConfig cfg = a->lattice_cfg;
        cfg.cell_size = a->cell_size.value_or(0.0);
        const std::optional<render::EvidenceDef> evidence = evidenceDef(a->evidence);
        if (evidence) render::checkEvidenceDef(*evidence);
        if (a->perturb) cfg.perturbation = sim::readPerturbationFile(*a->perturb, sim::PerturbationFamily::kLattice);
        return rollout(
            *a, "lattice rollout", "lattice", "max_position_error_mm",
            [&](const PlanRequest& req) {
              inst = lat::readInstanceFile(req.instance_path);
              return planOnce(req, a->plan.options, lat::latticePlanners(), *inst, plan,
                              [](const lat::Instance& i, const lat::Plan& p) { return lat::validatePlan(i, p.operations); });
            },
            [&](const sim::RolloutDef& def) {
              if (evidence)
                return sim::runEpisodes(def, [&](int k, std::uint64_t seed) {
                  sim::LatticeSimConfig c = cfg;
                  c.perturbation_seed = seed;
                  const render::LatticeSimulation s = render::simulateLattice(*inst, *plan, c, episodeEvidence(*evidence, k));
                  return s.report.timed_out ? sim::latticeReportToJson(s.report) : s.json;
                });
              return sim::rolloutLattice(*inst, *plan, cfg, def);
            });
      });
  declareCommonOptions(c, *a);
  addLatticeSimulateOptions(c, a->lattice_cfg, a->cell_size);
  a->evidence.def = render::latticeEvidenceDefaults();
  addEvidenceOptions(c, a->evidence);
  option(c, "--episode-time-limit", a->lattice_cfg.time_limit_s, "SEC", "seconds of wall clock for each episode")
      ->check(positive());
}

}  // namespace rearrange::cli
