#pragma once
// Rollouts (issue 14): one plan executed in K episodes, each with its own perturbation seed
// deriveSeed(seed, episode), each in its own forked process, J at a time, and the statistics of
// their reports. Episode k's report depends on (seed, k) alone, so the reports and the summary
// are the same bytes whatever J is (the fields that measure time aside: wall_time_s).
//
// A child that dies (a signal, an internal error) gives an "episode-error" record in place of
// its report, counted as a failed episode; the other episodes go on.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rearrange/common/json_reader.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/sim/executor.h"
#include "rearrange/sim/lattice_executor.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::sim {

struct RolloutDef {
  int episodes = 10;       // K >= 1
  std::uint64_t seed = 1;  // episode k's perturbation seed is deriveSeed(seed, k)
  int jobs = 1;            // J >= 1 episode processes at a time
  // Called in the parent after every finished episode (done of total, successes so far).
  std::function<void(int done, int total, int successes)> progress;
};

// Episode k (0-based) runs run(k, deriveSeed(def.seed, k)) in a forked child; returns the
// reports in episode order, each with "episode" and "seed" first. Throws std::invalid_argument
// for episodes or jobs below 1.
std::vector<Json> runEpisodes(const RolloutDef& def, const std::function<Json(int, std::uint64_t)>& run);

// The executors' rollouts: config as for one episode, its perturbation_seed set per episode.
std::vector<Json> rolloutTabletop(const tabletop::Instance& instance, const tabletop::Plan& plan,
                                  const SimConfig& config, const RolloutDef& def);
std::vector<Json> rolloutLattice(const lattice::Instance& instance, const lattice::Plan& plan,
                                 const LatticeSimConfig& config, const RolloutDef& def);

// Linear interpolation between closest ranks; p in [0, 1]; values must not be empty.
double percentile(std::vector<double> values, double p);

// The summary of a rollout's reports: type "rollout-summary", family, episodes, successes,
// success_rate, ERROR_KEY as {p50, p95, max} over the episodes that have one (error_key is
// max_goal_error_mm for the tabletop, max_position_error_mm for the lattice), episode_errors,
// sim_time_s (summed over the episodes), wall_time_s (the whole rollout, planning aside).
Json rolloutSummary(const std::vector<Json>& reports, const std::string& family, const std::string& error_key,
                    double wall_time_s);

}  // namespace rearrange::sim
