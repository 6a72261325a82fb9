// `rearrange bench`: run an experiment spec into a resumable JSON Lines log, one shard of it, or
// merge the shards' logs.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <set>

#include "args.h"
#include "bench_log.h"
#include "bench_run.h"
#include "bench_spec.h"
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
class Progress {
 public:
  Progress(std::size_t total, std::size_t already)
      : total_(total), done_(already), start_done_(already) {}
  void step() {
    ++done_;
    if (!enabled_) return;
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = secs > 0 ? static_cast<double>(done_ - start_done_) / secs : 0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0;
    std::fprintf(stderr, "\rbench: %zu/%zu runs, %.2f runs/s, ETA %.0f s   ", done_, total_, rate,
                 eta);
    if (done_ == total_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_ = ::isatty(STDERR_FILENO) != 0;
  std::size_t total_, done_, start_done_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

bool isFailure(const Json& row) {
  const std::string status = row.value("status", "");
  return status == "crashed" || status == "killed" || status == "error" ||
         (status == "solved" && !(row.contains("valid") && row["valid"] == true));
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

  // One writer per log: the lock is held from here to the end of the sweep.
  std::optional<bench::LogFile> log;
  std::set<std::string> done;
  bool failed = false;
  if (!out.empty()) {
    log.emplace(out);
    const std::string text = log->readAll();
    if (text.find('\n') == std::string::npos) {
      // new, or a sweep killed before its header was whole; anything else is someone's file
      if (!bench::isTornHeader(text))
        throw InputError(out + ": is not a bench log (nor empty); remove it or choose another -o");
      log->reset(header);
    } else {
      const bench::Log old = bench::parseLog(text, out);
      for (const char* field : {"spec", "size", "shard"})
        if (old.header[field] != header[field])
          throw InputError(out + ": is a log of another sweep (header." + field +
                           " differs); remove it or choose another -o");
      bench::checkRows(old, bench::enumerateRuns(spec), shard, out);
      for (const Json& row : old.rows) {
        done.insert(row["key"].get<std::string>());
        failed = failed || isFailure(row);
      }
      if (old.torn_tail) std::cerr << "bench: " << out << ": dropped a torn last line; resuming\n";
      log->truncate(old.whole_bytes);
    }
  } else {
    std::cout << header.dump() << "\n" << std::flush;
  }

  const bench::StopOnSignals stop;
  Progress progress(runs.size(), done.size());
  std::size_t interrupted = 0;
  for (const bench::RunDef& r : runs) {
    if (bench::StopOnSignals::signal() != 0) break;
    if (done.count(r.key)) continue;
    const Json row = bench::runIsolated(spec, r, log ? log->fd() : -1);
    if (bench::isInterrupted(row)) {
      ++interrupted;
      std::cerr << "bench: run " << r.key << " interrupted (" << row["message"].get<std::string>()
                << "); not logged, a resume runs it again\n";
    } else if (log) {
      log->append(row);
    } else {
      std::cout << row.dump() << "\n" << std::flush;
    }
    failed = failed || isFailure(row);
    progress.step();
  }
  if (const int sig = bench::StopOnSignals::signal()) {
    std::cerr << "bench: stopped by " << strsignal(sig) << "; every finished run is logged"
              << (out.empty() ? std::string() : "; the same command resumes the sweep") << "\n";
    return 128 + sig;
  }
  if (interrupted > 0) {
    std::cerr << "bench: " << interrupted << " runs were interrupted and are not in the log\n";
    return 1;
  }
  return failed ? 1 : 0;
}

}  // namespace rearrange::cli
