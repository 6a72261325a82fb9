#include "rearrange/sim/rollout.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <stdexcept>

#include "rearrange/common/rng.h"

namespace rearrange::sim {
namespace {

struct Child {
  int episode = 0;
  pid_t pid = -1;
  int fd = -1;
  std::string text;
};

// Writes all of text to fd; false when the pipe broke.
bool writeAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// The child: the episode's report on the pipe, exit 0; an exception's message, exit 3.
[[noreturn]] void runChild(int fd, int episode, std::uint64_t seed,
                           const std::function<Json(int, std::uint64_t)>& run) {
  int code = 0;
  std::string text;
  try {
    text = run(episode, seed).dump();
  } catch (const std::exception& e) {
    text = e.what();
    code = 3;
  } catch (...) {
    text = "unknown exception";
    code = 3;
  }
  writeAll(fd, text);
  ::close(fd);
  ::_exit(code);
}

Json errorRecord(const std::string& message) {
  return Json{{"type", "episode-error"}, {"success", false}, {"error", message}};
}

// Waits for the child and turns what it wrote into its report.
Json collect(Child& c) {
  int status = 0;
  while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    return errorRecord("the episode's process was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
                       strsignal(WTERMSIG(status)) + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return errorRecord("the episode failed: " + (c.text.empty() ? std::string("no message") : c.text));
  try {
    return parseJson(c.text, "episode " + std::to_string(c.episode));
  } catch (const InputError& e) {
    return errorRecord(e.what());
  }
}

}  // namespace

std::vector<Json> runEpisodes(const RolloutDef& def, const std::function<Json(int, std::uint64_t)>& run) {
  if (def.episodes < 1) throw std::invalid_argument("runEpisodes: episodes must be at least 1");
  if (def.jobs < 1) throw std::invalid_argument("runEpisodes: jobs must be at least 1");
  std::vector<Json> reports(static_cast<std::size_t>(def.episodes));
  std::vector<Child> running;
  int next = 0, done = 0, successes = 0;
  const auto finish = [&](Child& c) {
    Json report = collect(c);
    const std::uint64_t seed = deriveSeed(def.seed, static_cast<std::uint64_t>(c.episode));
    Json line{{"episode", c.episode}, {"seed", seed}};
    for (auto it = report.begin(); it != report.end(); ++it) line[it.key()] = it.value();
    const bool ok = line.value("success", false);
    reports[static_cast<std::size_t>(c.episode)] = std::move(line);
    ++done;
    successes += ok ? 1 : 0;
    if (def.progress) def.progress(done, def.episodes, successes);
  };
  while (done < def.episodes) {
    // start children up to J
    while (next < def.episodes && static_cast<int>(running.size()) < def.jobs) {
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error(std::string("rollout: pipe: ") + std::strerror(errno));
      const std::uint64_t seed = deriveSeed(def.seed, static_cast<std::uint64_t>(next));
      const pid_t pid = ::fork();
      if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw std::runtime_error(std::string("rollout: fork: ") + std::strerror(errno));
      }
      if (pid == 0) {
        ::close(fds[0]);
        for (const Child& c : running) ::close(c.fd);
        runChild(fds[1], next, seed, run);
      }
      ::close(fds[1]);
      running.push_back({next, pid, fds[0], {}});
      ++next;
    }
    // read whatever the children wrote; a closed pipe ends a child
    std::vector<pollfd> polls;
    for (const Child& c : running) polls.push_back({c.fd, POLLIN, 0});
    if (::poll(polls.data(), polls.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("rollout: poll: ") + std::strerror(errno));
    }
    for (std::size_t i = running.size(); i-- > 0;) {
      if (polls[i].revents == 0) continue;
      char buffer[65536];
      const ssize_t n = ::read(running[i].fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        running[i].text.append(buffer, static_cast<std::size_t>(n));
        continue;
      }
      ::close(running[i].fd);
      finish(running[i]);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  return reports;
}

std::vector<Json> rolloutTabletop(const tabletop::Instance& instance, const tabletop::Plan& plan,
                                  const SimConfig& config, const RolloutDef& def) {
  return runEpisodes(def, [&](int, std::uint64_t seed) {
    SimConfig cfg = config;
    cfg.perturbation_seed = seed;
    return reportToJson(simulatePlan(instance, plan, cfg));
  });
}

std::vector<Json> rolloutLattice(const lattice::Instance& instance, const lattice::Plan& plan,
                                 const LatticeSimConfig& config, const RolloutDef& def) {
  return runEpisodes(def, [&](int, std::uint64_t seed) {
    LatticeSimConfig cfg = config;
    cfg.perturbation_seed = seed;
    return latticeReportToJson(simulateLatticePlan(instance, plan, cfg));
  });
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) throw std::invalid_argument("percentile: no values");
  std::sort(values.begin(), values.end());
  const double pos = p * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (pos - static_cast<double>(lo));
}

Json rolloutSummary(const std::vector<Json>& reports, const std::string& family, const std::string& error_key,
                    double wall_time_s) {
  int successes = 0, errors = 0;
  double sim_time = 0;
  std::vector<double> values;
  for (const Json& r : reports) {
    successes += r.value("success", false) ? 1 : 0;
    if (r.value("type", "") == "episode-error") ++errors;
    if (r.contains(error_key) && r[error_key].is_number()) values.push_back(r[error_key].get<double>());
    if (r.contains("sim_time_s") && r["sim_time_s"].is_number()) sim_time += r["sim_time_s"].get<double>();
  }
  const int n = static_cast<int>(reports.size());
  Json stats = values.empty() ? Json{{"p50", nullptr}, {"p95", nullptr}, {"max", nullptr}}
                              : Json{{"p50", percentile(values, 0.5)},
                                     {"p95", percentile(values, 0.95)},
                                     {"max", *std::max_element(values.begin(), values.end())}};
  Json out{{"type", "rollout-summary"},
           {"family", family},
           {"episodes", n},
           {"successes", successes},
           {"success_rate", n > 0 ? static_cast<double>(successes) / n : 0.0},
           {error_key, stats},
           {"episode_errors", errors},
           {"sim_time_s", sim_time},
           {"wall_time_s", wall_time_s}};
  // closed-loop episodes: their corrections and re-plans, in total and per episode
  for (const char* key : {"corrections", "replans"}) {
    bool any = false;
    std::size_t total = 0;
    for (const Json& r : reports)
      if (r.contains(key) && r[key].is_array()) {
        any = true;
        total += r[key].size();
      }
    if (any) out[key] = {{"total", total}, {"per_episode", n > 0 ? static_cast<double>(total) / n : 0.0}};
  }
  // tabletop: objects the robot moved without handling them, and the episodes that did so
  if (family == "tabletop") {
    int episodes = 0, objects = 0;
    for (const Json& r : reports) {
      if (!r.contains("objects") || !r["objects"].is_array()) continue;
      int here = 0;
      for (const Json& o : r["objects"]) here += o.value("disturbed", false) ? 1 : 0;
      objects += here;
      episodes += here > 0 ? 1 : 0;
    }
    out["disturbed"] = {{"episodes", episodes}, {"objects", objects}};
  }
  return out;
}

}  // namespace rearrange::sim
