// `rearrange bench`: run an experiment spec into a resumable JSON Lines log, one shard of it, or
// merge the shards' logs.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/bench/log.h"
#include "rearrange/bench/sweep.h"
#include "rearrange/bench/spec.h"
#include "commands.h"
#include "rearrange/common/file_io.h"
#include "rearrange/common/json_reader.h"

namespace rearrange::cli {
namespace {

// done/total, rate and ETA, rewritten in place; only when stderr is a terminal.
void showProgress(const bench::SweepResult& so_far, std::chrono::steady_clock::time_point start) {
  if (::isatty(STDERR_FILENO) == 0) return;
  const std::size_t this_call = so_far.ran + so_far.interrupted;
  const std::size_t done = so_far.resumed + so_far.from_reference + this_call,
                    total = so_far.runs_in_shard;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double rate = secs > 0 ? static_cast<double>(this_call) / secs : 0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0;
  std::fprintf(stderr, "\rbench: %zu/%zu runs, %.2f runs/s, ETA %.0f s   ", done, total, rate, eta);
  if (done == total) std::fprintf(stderr, "\n");
}

struct MergeArgs {
  std::vector<std::string> logs;
  std::string out;
};

int merge(const MergeArgs& a) {
  std::vector<bench::Log> logs;
  for (const std::string& path : a.logs) {
    logs.push_back(bench::readLog(path));
    if (logs.back().torn_tail)
      std::cerr << "bench merge: " << path << ": dropped a torn last line\n";
  }
  const bench::Merged m = bench::mergeLogs(logs, a.logs);
  emit(bench::logText(m.header, m.rows), a.out);
  if (m.missing > 0) {
    std::cerr << "bench merge: " << m.missing << " of " << m.header["runs_total"]
              << " runs are in no log\n";
    return 1;
  }
  return 0;
}

struct BenchArgs {
  std::string spec;
  std::string size;
  std::string out;
  std::optional<std::string> shard;
  std::string reference;
  int jobs = 1;
  bool check = false;
};

int bench(const BenchArgs& a) {
  if (a.spec.empty()) throw UsageError("SPEC is missing");
  const std::string spec_path = a.spec, size = a.size, out = a.out;
  const bench::Spec spec = bench::readSpec(spec_path, size);
  const bench::Shard shard = a.shard ? bench::parseShard(*a.shard) : bench::Shard{};
  // here too: --check (tools/slurm/submit) refuses before queueing
  bench::checkShardable(spec, shard, !a.reference.empty());
  std::vector<bench::RunDef> runs;
  for (const bench::RunDef& r : bench::enumerateRuns(spec))
    if (bench::inShard(r, shard)) runs.push_back(r);
  const Json header = bench::makeHeader(spec, spec_path, size, shard, runs.size());
  if (a.check) {
    if (!a.reference.empty()) bench::referenceRows(spec, size, a.reference);  // the sweep does too
    std::cout << Json{{"runs_total", header["runs_total"]}, {"runs_in_shard", runs.size()}}.dump()
              << "\n";
    return 0;
  }

  bench::SweepDef def;
  def.spec_path = spec_path;
  def.size = size;
  def.shard = shard;
  def.log_path = out;
  def.jobs = a.jobs;
  def.reference_path = a.reference;
  const auto start = std::chrono::steady_clock::now();
  def.on_run = [&](const bench::RunDef&, const Json&, const bench::SweepResult& so_far) {
    showProgress(so_far, start);
  };
  const bench::SweepResult result = bench::runSweep(spec, def);
  if (result.stop_signal != 0) {
    std::cerr << "bench: stopped by " << strsignal(result.stop_signal) << "; every finished run is logged"
              << (out.empty() ? std::string() : "; the same command resumes the sweep") << "\n";
  } else if (result.interrupted > 0) {
    std::cerr << "bench: " << result.interrupted << " runs were interrupted and are not in the log\n";
  }
  return result.exitCode();
}

// The sizes a spec file names, for --size's help ("" when it names none or cannot be read: the
// sweep itself says what is wrong with it).
std::string specSizes(const std::string& path) {
  try {
    const Json spec = parseJson(readFile(path), path);
    std::vector<std::string> sizes;
    if (spec.contains("sizes") && spec["sizes"].is_object())
      for (auto it = spec["sizes"].begin(); it != spec["sizes"].end(); ++it) sizes.push_back(it.key());
    return CLI::detail::join(sizes, ", ");
  } catch (const std::exception&) {
    return "";
  }
}

}  // namespace

void declareBenchCommands(Commands& cli) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App& c = cli.add(
      cli.root(), "bench", "run an experiment spec into a resumable JSON Lines log",
      "  Runs every run of the experiment SPEC (scenes/experiments/*.json) at size NAME, each in a\n"
      "  forked child with a fresh planner and its own seed, re-checking every plan with the\n"
      "  validator; writes a JSON Lines log (header, then one row per run; to stdout without -o).\n"
      "  When LOG exists the sweep resumes: finished runs are kept and skipped. --shard I/N runs\n"
      "  the deterministic slice I of N; bench merge combines the shards' logs into the log the\n"
      "  whole sweep would have written. Progress goes to stderr when it is a terminal. Exit 0\n"
      "  when every run finished, 1 when a run crashed, was killed or its plan failed the\n"
      "  validator (the rows say which). rearrange bench SPEC --help lists the spec's sizes.",
      [a] { return bench(*a); });
  CLI::Option* size = option(c, "--size", a->size, "NAME",
                             "a size the spec names (default: its top level, the paper's size)");
  positional(c, "SPEC", a->spec, "the experiment spec", true)->each([size](const std::string& path) {
    const std::string sizes = specSizes(path);
    if (!sizes.empty())
      size->description("a size of this spec: " + sizes + " (default: its top level, the paper's size)");
  });
  option(c, "-o", a->out, "LOG", "the log: written, or resumed when it exists (default: stdout)");
  option(c, "--shard", a->shard, "I/N", "run only the deterministic slice I of N");
  option(
      c, "--reference", a->reference, "LOG",
      "relative time limits: the reference's runs and mean times from LOG (a log of this spec and "
      "size holding every reference run); the reference is not rerun and --shard is allowed");
  option(c, "--jobs", a->jobs, "N",
         "runs at once, each in its own child (the log gets the same rows whatever N is; more than the "
         "machine's cores, or than its cores less its load, draws a warning)")
      ->check(closedRange(1, bench::kMaxJobs));
  flag(c, "--check", a->check, "only check the spec and print {runs_total, runs_in_shard}");
  c.require_subcommand(0, 1);
  c.group(kExperimentsGroup);

  auto m = std::make_shared<MergeArgs>();
  CLI::App& merge_cmd = cli.add(
      c, "merge", "combine the logs of a sweep's shards into one",
      "  Exit 0, or 1 when the merged logs miss runs.", [m] { return merge(*m); });
  positional(merge_cmd, "LOG", m->logs, "the shards' logs");
  option(merge_cmd, "-o", m->out, "OUT", "write the merged log here")->required();
}

}  // namespace rearrange::cli
