#include "rearrange/bench/run.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <functional>
#include <optional>
#include <stdexcept>

#include "rearrange/bench/external.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/lattice/validator.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"
#include "rearrange/tabletop/stands.h"
#include "rearrange/tabletop/trlb_import.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::bench {
namespace {

namespace tt = rearrange::tabletop;
namespace lat = rearrange::lattice;

Json rowHead(const Spec& spec, const RunDef& r) {
  Json row{{"type", "run"},
           {"index", r.index},
           {"key", r.key},
           {"planner", r.planner->label},
           {"planner_name", r.planner->planner},
           {"options", r.planner->options_json},
           {"n", r.n}};
  if (spec.family == Family::kTabletop) {
    row["robot"] = r.robot;
    row["density"] = r.density;
    if (r.reach > 0) row["reach"] = r.reach;
  } else {
    row["dimension"] = r.dimension;
    row["buffers"] = r.buffers;
    row["pick_swap_cost"] = r.pick_swap_cost;
    row["travel_cost"] = r.travel_cost;
  }
  row["instance"] = r.instance;
  row["instance_seed"] = r.instance_seed;
  row["time_limit_s"] = r.time_limit_s;
  if (r.time_multiple > 0) row["time_multiple"] = r.time_multiple;
  row["iterations"] = spec.iterations ? Json(*spec.iterations) : Json(nullptr);
  row["run"] = r.run;
  row["seed"] = r.seed;
  if (!r.planner->command.empty()) row["command"] = r.planner->command;
  return row;
}

// The fields of a run that ended without a plan of its own (it crashed, was killed, threw, or
// its external command failed).
void markFailed(Json& row, const std::string& status, const std::string& message) {
  row["status"] = status;
  for (const char* f : {"cost", "actions", "time_to_first_s", "time_to_best_s"}) row[f] = nullptr;
  row["valid"] = false;
  row["verdict"] = "no plan";
  row["message"] = message;
  row["optimal"] = nullptr;
  row["profile"] = nullptr;
  row["peak_rss_mib"] = nullptr;
}

// The outcome fields every family shares.
void addOutcome(Json& row, SolveStatus status, const PlanStats& stats, std::size_t actions,
                double cost, bool valid, const std::string& verdict) {
  const bool solved = status == SolveStatus::kSolved;
  row["status"] = solveStatusName(status);
  row["cost"] = solved ? Json(cost) : Json(nullptr);
  row["actions"] = solved ? Json(actions) : Json(nullptr);
  row["time_to_first_s"] = stats.time_to_first_s >= 0 ? Json(stats.time_to_first_s) : Json(nullptr);
  row["time_to_best_s"] = stats.time_to_best_s >= 0 ? Json(stats.time_to_best_s) : Json(nullptr);
  row["planning_time_s"] = stats.planning_time_s;
  row["iterations_done"] = stats.iterations;
  row["lower_bound"] = stats.lower_bound;
  // the planner's proof that its plan is optimal within its model; null: it does not say
  row["optimal"] = stats.optimal ? Json(*stats.optimal) : Json(nullptr);
  row["valid"] = valid;
  row["verdict"] = verdict;
  row["message"] = stats.message;
  Json seconds = Json::array(), iterations = Json::array(), costs = Json::array();
  for (const TracePoint& p : stats.trace) {
    seconds.push_back(p.seconds);
    iterations.push_back(p.iteration);
    costs.push_back(p.cost);
  }
  row["trace_s"] = seconds;
  row["trace_iteration"] = iterations;
  row["trace_cost"] = costs;
  row["counters"] = Json(stats.counters);
  row["profile"] = stats.profile.empty() ? Json(nullptr) : Json(stats.profile);
  row["peak_rss_mib"] = nullptr;
}

// The validator's verdict on a solved plan: valid and costing what the planner says.
std::string verdictOf(bool solved, bool valid, const std::string& reason, double planner_cost,
                      double checked) {
  if (!solved) return "no plan";
  if (!valid) return reason;
  if (std::abs(planner_cost - checked) > 1e-6 * std::max(1.0, std::abs(checked)))
    return "cost mismatch: planner " + Json(planner_cost).dump() + ", validator " +
           Json(checked).dump();
  return "valid";
}

Termination terminationOf(const Spec& spec, const RunDef& r) {
  Termination t = Termination::timeLimit(r.time_limit_s);
  return spec.iterations ? t.withIterations(*spec.iterations) : t;
}

tt::Instance tabletopInstance(const Spec& spec, const RunDef& r) {
  const tt::RobotType robot = tt::parseRobotType(r.robot, "robots");
  if (!spec.instances.suite_dir.empty()) {
    const std::string d = Json(r.density).dump(), n = std::to_string(r.n);
    const std::string dir = spec.instances.suite_dir + "/D=" + d + "/n=" + n + "/";
    auto file = [&](int id) { return dir + std::to_string(id) + "_" + n + "_" + d + ".json"; };
    tt::TrlbImportDef def;
    def.robot = robot;
    const tt::Instance pair = tt::importTrlbPair(file(r.instance), file(r.instance + 1), def);
    if (!(r.reach > 0)) return pair;
    tt::InstanceDef with = pair.definition();
    with.robot.reach = r.reach;
    return tt::Instance::create(std::move(with));
  }
  tt::GeneratorDef def;
  def.objects = r.n;
  def.density = r.density;
  def.robot = robot;
  def.name = r.key;
  if (spec.table) def.table = {spec.table->first, spec.table->second};
  if (r.reach > 0) def.reach = r.reach;  // it draws nothing: one arrangement for every reach
  Rng rng(r.instance_seed);
  return tt::generateInstance(def, rng);
}

// The family's functions the runner needs besides its registry.
template <typename InstanceT, typename PlanT>
struct FamilyIo {
  std::string (*instance_text)(const InstanceT&);
  PlanT (*plan_from_json)(const Json&);
};

// The run's external command plans `inst`; its plan is read in the published format. A plan
// without "cost" is charged what the validator computes; one with a cost must match it.
template <typename InstanceT, typename PlanT>
std::optional<PlanT> planExternally(const InstanceT& inst, const Spec& spec, const RunDef& r,
                                    Json& row, const FamilyIo<InstanceT, PlanT>& io) {
  const ExternalPlan ext = runExternalPlanner(spec, r, io.instance_text(inst));
  if (ext.failure.empty()) {
    try {
      PlanT plan = io.plan_from_json(ext.plan);
      plan.stats.planning_time_s = ext.seconds;  // timed from outside, whatever it says
      if (!ext.plan.contains("cost")) plan.cost.total = std::numeric_limits<double>::quiet_NaN();
      return plan;
    } catch (const InputError& e) {
      markFailed(row, "error", std::string("the command's plan: ") + e.what());
    }
  } else {
    markFailed(row, ext.failure, ext.message);
  }
  row["planning_time_s"] = ext.seconds;
  return std::nullopt;
}

// A fresh planner of the run (or its external command) solves `inst` under the run's limits
// and seed; the validator (found by argument-dependent lookup in the family's namespace)
// re-checks the plan. Empty when an external command gave no plan (the row says why).
// `fit`, when given, turns a solved plan made on `plan_on` into one of `inst` (it throws
// InputError when it cannot); without it the planner plans on `inst` itself.
template <typename Registry, typename InstanceT, typename PlanT, typename Steps>
std::optional<PlanT> solveChecked(
    const Registry& registry, const InstanceT& plan_on, const InstanceT& inst, const Spec& spec,
    const RunDef& r, Json& row, Steps steps, const FamilyIo<InstanceT, PlanT>& io,
    const std::function<PlanT(const InstanceT&, PlanT)>& fit = nullptr) {
  std::optional<PlanT> plan;
  if (r.planner->command.empty()) {
    auto planner = registry.create(r.planner->planner, r.planner->options);
    Rng rng(r.seed);
    plan = planner->solve(plan_on, terminationOf(spec, r), rng);
  } else {
    plan = planExternally(plan_on, spec, r, row, io);
    if (!plan) return plan;
  }
  const bool solved = plan->status == SolveStatus::kSolved;
  std::string unfit;
  if (fit && solved) {
    try {
      plan = fit(inst, std::move(*plan));
    } catch (const InputError& e) {
      unfit = e.what();
    }
  }
  const auto v = validatePlan(inst, steps(*plan));
  if (std::isnan(plan->cost.total)) plan->cost = v.cost;
  const std::string verdict =
      unfit.empty() ? verdictOf(solved, v.valid, v.reason, plan->cost.total, v.cost.total)
                    : "stands: " + unfit;
  addOutcome(row, plan->status, plan->stats, steps(*plan).size(), plan->cost.total,
             solved && verdict == "valid", verdict);
  return plan;
}

Json runTabletop(const Spec& spec, const RunDef& r, Json row) {
  const tt::Instance inst = tabletopInstance(spec, r);
  const FamilyIo<tt::Instance, tt::Plan> io{
      [](const tt::Instance& i) { return tt::toText(tt::instanceToJson(i)); }, tt::planFromJson};
  const auto steps = [](const tt::Plan& p) -> const auto& { return p.actions; };
  // "stands": "optimal": planned in the closest-point model, then fitted to the reach
  const auto plan = r.planner->optimal_stands
                        ? solveChecked<tt::PlannerRegistry, tt::Instance, tt::Plan>(
                              tt::tabletopPlanners(), tt::withoutReach(inst), inst, spec, r, row,
                              steps, io, tt::withOptimalStands)
                        : solveChecked(tt::tabletopPlanners(), inst, inst, spec, r, row, steps, io);
  row["travel"] = !plan || row["cost"].is_null() ? Json(nullptr) : Json(plan->cost.travel);
  return row;
}

Json runLattice(const Spec& spec, const RunDef& r, Json row) {
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(r.n))));
  lat::GeneratorDef def{r.dimension == 1 ? 1 : side, r.dimension == 1 ? r.n : side, r.buffers,
                        r.pick_swap_cost, r.travel_cost};
  Rng instance_rng(r.instance_seed);
  const lat::Instance inst = lat::generateInstance(def, instance_rng);
  const FamilyIo<lat::Instance, lat::Plan> io{
      [](const lat::Instance& i) { return lat::toText(lat::instanceToJson(i)); }, lat::planFromJson};
  const auto plan = solveChecked(
      lat::latticePlanners(), inst, inst, spec, r, row,
      [](const lat::Plan& p) -> const auto& { return p.operations; }, io);
  row["cells"] = inst.cells();
  row["distance"] = !plan || row["cost"].is_null() ? Json(nullptr) : Json(plan->cost.distance);
  return row;
}

// A row for a run that ended without one of its own.
Json failedRow(const Spec& spec, const RunDef& r, const std::string& status,
               const std::string& message) {
  Json row = rowHead(spec, r);
  markFailed(row, status, message);
  return row;
}

bool writeAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    done += static_cast<std::size_t>(w);
  }
  return true;
}

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void onStopSignal(int sig) { g_stop_signal = sig; }
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

// Signals a process raises by what it does itself; any other signal came from outside.
bool selfInflicted(int sig) {
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS, SIGXCPU, SIGXFSZ})
    if (sig == s) return true;
  return false;
}

// In the forked child: die with the sweep, default signal actions, no copy of the log.
// The stop signals are blocked across fork(), so one that arrives before the child has its
// default actions back is not swallowed by the sweep's handler but kills the child afterwards.
void becomeRunChild(pid_t parent, int close_in_child, const sigset_t& before) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);  // the sweep died before prctl took effect
  for (int sig : kStopSignals) std::signal(sig, SIG_DFL);
  ::sigprocmask(SIG_SETMASK, &before, nullptr);
  if (close_in_child >= 0) ::close(close_in_child);
}

}  // namespace

StopOnSignals::StopOnSignals() {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: the wait for the child wakes up
  for (int sig : kStopSignals) ::sigaction(sig, &sa, nullptr);
}

StopOnSignals::~StopOnSignals() {
  for (int sig : kStopSignals) std::signal(sig, SIG_DFL);
}

int StopOnSignals::signal() { return g_stop_signal; }

bool isInterrupted(const Json& row) { return row.value("status", "") == "interrupted"; }

const std::vector<std::string>& timingFields() {
  static const std::vector<std::string> fields = {"time_to_first_s", "time_to_best_s",
                                                  "planning_time_s", "trace_s", "peak_rss_mib"};
  return fields;
}

Json runInProcess(const Spec& spec, const RunDef& r) {
  try {
    Json row = rowHead(spec, r);
    return spec.family == Family::kTabletop ? runTabletop(spec, r, std::move(row))
                                            : runLattice(spec, r, std::move(row));
  } catch (const std::exception& e) {
    return failedRow(spec, r, "error", e.what());
  }
}

namespace {

// One run in its forked child, until its row is read whole (or it is killed).
struct Child {
  const RunDef* run = nullptr;
  pid_t pid = -1;
  int fd = -1;  // the read end of the child's row
  std::chrono::steady_clock::time_point deadline;
  std::string text;
  std::string stopped;  // why the sweep stopped it (empty: it was not)
  bool killed = false, ended = false;
};

// Forks the child of one run. `siblings`' pipes are closed in it: it keeps no other run's
// descriptors (the parent closed each child's write end right after forking it).
Child startChild(const Spec& spec, const RunDef& r, int close_in_child,
                 const std::vector<Child>& siblings) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  sigset_t stop_set, before;
  sigemptyset(&stop_set);
  for (int sig : kStopSignals) sigaddset(&stop_set, sig);
  ::pthread_sigmask(SIG_BLOCK, &stop_set, &before);
  const pid_t pid = ::fork();
  if (pid == 0) {
    becomeRunChild(parent, close_in_child, before);
    for (const Child& c : siblings) ::close(c.fd);
    ::close(fds[0]);
    const bool ok = writeAll(fds[1], runInProcess(spec, r).dump());
    ::_exit(ok ? 0 : 1);
  }
  const int err = errno;
  ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
  ::close(fds[1]);
  if (pid < 0) {
    ::close(fds[0]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(err));
  }
  Child c;
  c.run = &r;
  c.pid = pid;
  c.fd = fds[0];
  c.deadline = std::chrono::steady_clock::now() +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                   std::chrono::duration<double>(runDeadlineSeconds(spec, r)));
  return c;
}

// Reaps an ended child and describes its outcome as a row.
Json reapChild(const Spec& spec, Child& c) {
  ::close(c.fd);
  c.fd = -1;
  int status = 0;
  rusage usage{};
  while (::wait4(c.pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  c.pid = -1;
  const RunDef& r = *c.run;
  const double peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
  Json row;
  if (!c.stopped.empty()) {
    row = failedRow(spec, r, "interrupted", c.stopped);
  } else if (WIFSIGNALED(status) && !c.killed && !selfInflicted(WTERMSIG(status))) {
    row = failedRow(spec, r, "interrupted",
                    std::string("the run got ") + strsignal(WTERMSIG(status)));
  } else if (c.killed) {
    row = failedRow(spec, r, "killed", "no result within twice the time limit plus " + Json(spec.kill_grace_s).dump() + " s");
  } else if (WIFSIGNALED(status) || !WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
             c.text.empty()) {
    row = failedRow(spec, r, "crashed",
                    WIFSIGNALED(status) ? std::string("signal ") + strsignal(WTERMSIG(status))
                                        : "exit without a row");
  } else {
    row = Json::parse(c.text, nullptr, false);
    if (row.is_discarded()) row = failedRow(spec, r, "crashed", "the run's row did not parse");
  }
  row["peak_rss_mib"] = peak_mib;
  return row;
}

// Children still running when the pool unwinds (a callback threw) are killed and reaped.
struct ChildGuard {
  std::vector<Child>& children;
  ~ChildGuard() {
    for (Child& c : children) {
      if (c.fd >= 0) ::close(c.fd);
      if (c.pid <= 0) continue;
      ::kill(c.pid, SIGKILL);
      while (::waitpid(c.pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    }
  }
};

// Reads what the ready children wrote, waiting at most 0.2 s (a stop signal interrupts the
// poll of one thread only) or until the nearest deadline; marks the ones whose row is whole.
// With `stop` (why the sweep stops) every child is killed instead.
void pollChildren(std::vector<Child>& active, const std::string& stop) {
  const auto now = std::chrono::steady_clock::now();
  double wait_s = 0.2;
  std::vector<pollfd> fds;
  for (Child& c : active) {
    if (!stop.empty()) {
      ::kill(c.pid, SIGKILL);
      c.stopped = stop;
      c.ended = true;
    } else if (now >= c.deadline) {
      ::kill(c.pid, SIGKILL);
      c.killed = c.ended = true;
    } else {
      wait_s = std::min(wait_s, std::chrono::duration<double>(c.deadline - now).count());
    }
    fds.push_back(pollfd{c.fd, POLLIN, 0});
  }
  for (const Child& c : active)
    if (c.ended) return;
  const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(wait_s * 1000) + 1);
  if (ready <= 0) return;  // timeout, or EINTR: the next call looks at the signal
  char buf[65536];
  for (std::size_t i = 0; i < active.size(); ++i) {
    if (fds[i].revents == 0) continue;
    const ssize_t got = ::read(active[i].fd, buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      active[i].ended = true;
    } else {
      active[i].text.append(buf, static_cast<std::size_t>(got));
    }
  }
}

}  // namespace

void runIsolatedPool(const Spec& spec, const std::vector<const RunDef*>& runs, int jobs,
                     int close_in_child, const std::function<std::string()>& stop,
                     const std::function<void(const RunDef&, const Json&)>& on_row) {
  std::vector<Child> active;
  const ChildGuard guard{active};
  std::size_t next = 0;
  for (;;) {
    std::string why = stop();
    while (why.empty() && active.size() < static_cast<std::size_t>(std::max(jobs, 1)) &&
           next < runs.size()) {
      active.push_back(startChild(spec, *runs[next++], close_in_child, active));
      why = stop();
    }
    if (active.empty()) return;
    pollChildren(active, why);
    for (std::size_t i = 0; i < active.size();) {
      if (!active[i].ended) {
        ++i;
        continue;
      }
      Child ended = active[i];
      active.erase(active.begin() + static_cast<std::ptrdiff_t>(i));
      const Json row = reapChild(spec, ended);
      on_row(*ended.run, row);
    }
  }
}

Json runIsolated(const Spec& spec, const RunDef& r, int close_in_child) {
  Json row;
  runIsolatedPool(
      spec, {&r}, 1, close_in_child, [] { return std::string(); },
      [&](const RunDef&, const Json& got) { row = got; });
  return row;
}

}  // namespace rearrange::bench
