#include "rearrange/bench/external.h"

#include "rearrange/common/external_command.h"

namespace rearrange::bench {
namespace {

// The sweep's own deadline for a run of an external command comes after the command's, so the
// command's kill is the one that is recorded.
constexpr double kCommandMarginSeconds = 10;

// The last line of what the command said on stderr, for the row's message.
std::string lastLine(const std::string& text) {
  std::size_t end = text.find_last_not_of("\n\r ");
  if (end == std::string::npos) return {};
  const std::size_t start = text.rfind('\n', end);
  std::string line = text.substr(start == std::string::npos ? 0 : start + 1, end + 1 - (start == std::string::npos ? 0 : start + 1));
  if (line.size() > 300) line = line.substr(0, 297) + "...";
  return line;
}

}  // namespace

double runDeadlineSeconds(const Spec& spec, const RunDef& run) {
  return 2 * run.time_limit_s + spec.kill_grace_s +
         (run.planner->command.empty() ? 0 : kCommandMarginSeconds);
}

ExternalPlan runExternalPlanner(const Spec& spec, const RunDef& r, const std::string& instance_text) {
  PlannerCommandDef def;
  def.argv = r.planner->command;
  def.family = spec.family == Family::kTabletop ? "tabletop" : "lattice";
  def.instance_text = instance_text;
  def.time_limit_s = r.time_limit_s;
  def.seed = r.seed;
  def.iterations = spec.iterations;
  def.working_directory = spec.base_dir;
  def.kill_grace_s = spec.kill_grace_s;
  return runPlannerCommand(def);
}

ExternalPlan runPlannerCommand(const PlannerCommandDef& p) {
  CommandDef def;
  def.argv = p.argv;
  def.input = p.instance_text;
  def.environment = {{"REARRANGE_TIME_LIMIT", Json(p.time_limit_s).dump()},
                     {"REARRANGE_SEED", std::to_string(p.seed)},
                     {"REARRANGE_FAMILY", p.family}};
  if (p.iterations) def.environment.push_back({"REARRANGE_ITERATIONS", std::to_string(*p.iterations)});
  def.working_directory = p.working_directory;
  def.kill_after_s = 2 * p.time_limit_s + p.kill_grace_s;
  def.stop = p.stop;
  const CommandOutcome o = runCommand(def);
  ExternalPlan result;
  result.seconds = o.seconds;
  const std::string said = lastLine(o.err);
  const auto fail = [&](const char* status, const std::string& why) {
    result.failure = status;
    result.message = why + (said.empty() ? "" : "; its stderr ends: " + said);
    return result;
  };
  if (!o.started) return fail("error", o.message);
  if (o.killed) return fail("killed", "the command was " + o.message);
  if (!o.message.empty()) return fail("error", "the command " + o.message);
  try {
    result.plan = parseJson(o.out, "the command's output");
  } catch (const InputError& e) {
    return fail("error", e.what());
  }
  return result;
}

}  // namespace rearrange::bench
