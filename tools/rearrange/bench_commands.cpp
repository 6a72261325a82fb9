// `rearrange bench`: run an experiment spec into a resumable JSON Lines log, one shard of it, or
// merge the shards' logs.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>

#include "args.h"
#include "rearrange/bench/log.h"
#include "rearrange/bench/sweep.h"
#include "rearrange/bench/spec.h"
#include "commands.h"
#include "rearrange/common/file_io.h"

namespace rearrange::cli {
namespace {

constexpr const char* kUsage =
    "rearrange bench SPEC [--size NAME] [-o LOG] [--shard I/N] [--check]\n"
    "rearrange bench merge LOG... -o OUT\n"
    "  Runs every run of the experiment SPEC (scenes/experiments/*.json) at size NAME (default:\n"
    "  the spec's top level, the paper's size), each in a forked child with a fresh planner and\n"
    "  its own seed, re-checking every plan with the validator; writes a JSON Lines log (header,\n"
    "  then one row per run; to stdout without -o). When LOG exists the sweep resumes: finished\n"
    "  runs are kept and skipped. --shard I/N runs the deterministic slice I of N; merge combines\n"
    "  the shards' logs into the log the whole sweep would have written. Progress goes to stderr\n"
    "  when it is a terminal. Exit 0 when every run finished, 1 when a run crashed, was killed or\n"
    "  its plan failed the validator (the rows say which), or when merged logs miss runs.\n"
    "  --check: only check the spec and print {runs_total, runs_in_shard}.";

// done/total, rate and ETA, rewritten in place; only when stderr is a terminal.
void showProgress(const bench::SweepResult& so_far, std::chrono::steady_clock::time_point start) {
  if (::isatty(STDERR_FILENO) == 0) return;
  const std::size_t this_call = so_far.ran + so_far.interrupted;
  const std::size_t done = so_far.resumed + this_call, total = so_far.runs_in_shard;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double rate = secs > 0 ? static_cast<double>(this_call) / secs : 0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0;
  std::fprintf(stderr, "\rbench: %zu/%zu runs, %.2f runs/s, ETA %.0f s   ", done, total, rate, eta);
  if (done == total) std::fprintf(stderr, "\n");
}

int mergeCommand(const ArgList& argv) {
  Args a(argv, {"-o"});
  if (a.help()) {
    std::cout << kUsage << "\n";
    return 0;
  }
  a.requirePositional(1, 100000, kUsage);
  if (!a.has("-o")) throw InputError("-o: is required for merge");
  std::vector<bench::Log> logs;
  for (const std::string& path : a.positional()) {
    logs.push_back(bench::readLog(path));
    if (logs.back().torn_tail)
      std::cerr << "bench merge: " << path << ": dropped a torn last line\n";
  }
  const bench::Merged m = bench::mergeLogs(logs, a.positional());
  emit(bench::logText(m.header, m.rows), a.text("-o", ""));
  if (m.missing > 0) {
    std::cerr << "bench merge: " << m.missing << " of " << m.header["runs_total"]
              << " runs are in no log\n";
    return 1;
  }
  return 0;
}

}  // namespace

int benchCommand(const ArgList& argv) {
  if (!argv.empty() && argv[0] == "merge")
    return mergeCommand(ArgList(argv.begin() + 1, argv.end()));
  Args a(argv, {"--size", "-o", "--shard"}, {"--check"});
  if (a.help()) {
    std::cout << kUsage << "\n";
    return 0;
  }
  a.requirePositional(1, 1, kUsage);
  const std::string spec_path = a.positional()[0], size = a.text("--size", ""),
                    out = a.text("-o", "");
  const bench::Spec spec = bench::readSpec(spec_path, size);
  const bench::Shard shard =
      a.has("--shard") ? bench::parseShard(a.text("--shard", "")) : bench::Shard{};
  std::vector<bench::RunDef> runs;
  for (const bench::RunDef& r : bench::enumerateRuns(spec))
    if (bench::inShard(r, shard)) runs.push_back(r);
  const Json header = bench::makeHeader(spec, spec_path, size, shard, runs.size());
  if (a.flag("--check")) {
    std::cout << Json{{"runs_total", header["runs_total"]}, {"runs_in_shard", runs.size()}}.dump()
              << "\n";
    return 0;
  }

  bench::SweepDef def;
  def.spec_path = spec_path;
  def.size = size;
  def.shard = shard;
  def.log_path = out;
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

}  // namespace rearrange::cli
