#include "rearrange/bench/sweep.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "rearrange/bench/log.h"
#include "rearrange/bench/run.h"
#include "rearrange/common/input_error.h"

namespace rearrange::bench {

int SweepResult::exitCode() const {
  if (stop_signal != 0) return 128 + stop_signal;
  return !stopped.empty() || failed > 0 || interrupted > 0 ? 1 : 0;
}

std::vector<Json> referenceRows(const Spec& spec, const std::string& size,
                                const std::string& path) {
  if (!spec.relative_limits)
    throw InputError(
        "--reference: the spec has no relative time limits (time_limit_s.relative_to)");
  Log log;
  std::vector<RunDef> all = enumerateRuns(spec);
  try {
    log = readLog(path);
    for (const auto& [field, value] : {std::pair<const char*, Json>{"spec", spec.resolved},
                                       std::pair<const char*, Json>{"size", size}})
      if (log.header[field] != value)
        throw InputError(path + ": is a log of another sweep (header." + field + " differs)");
    checkRows(log, all, headerShard(log.header, path), path);
  } catch (const InputError& e) {
    throw InputError(std::string("--reference: ") + e.what());
  }
  std::vector<const Json*> by_index(all.size(), nullptr);
  for (const Json& row : log.rows) by_index[row["index"].get<std::size_t>()] = &row;
  std::vector<Json> out;
  std::size_t missing = 0, runs = 0;
  std::string first_missing;
  for (const RunDef& r : all) {
    if (r.planner->label != spec.relative_limits->reference) continue;
    ++runs;
    if (by_index[r.index]) {
      out.push_back(*by_index[r.index]);
    } else if (missing++ == 0) {
      first_missing = r.key;
    }
  }
  if (missing > 0)
    throw InputError("--reference: " + path + ": lacks " + std::to_string(missing) + " of the " +
                     std::to_string(runs) + " runs of the reference " +
                     spec.relative_limits->reference + " (the first: " + first_missing + ")");
  // every cell needs a time: a cell whose reference runs all failed has none
  try {
    applyReferenceTimes(all, referenceTimes(spec, out));
  } catch (const InputError& e) {
    throw InputError("--reference: " + path + ": " + e.what());
  }
  return out;
}

bool isFailure(const Json& row) {
  const std::string status = row.value("status", "");
  return status == "crashed" || status == "killed" || status == "error" ||
         (status == "solved" && !(row.contains("valid") && row["valid"] == true));
}

SweepResult runSweep(const Spec& spec, const SweepDef& def) {
  std::ostream& stream = def.stream ? *def.stream : std::cout;
  std::ostream& messages = def.messages ? *def.messages : std::cerr;
  checkShardable(spec, def.shard, !def.reference_path.empty());
  std::vector<RunDef> all = enumerateRuns(spec);
  std::vector<const RunDef*> runs;
  for (const RunDef& r : all)
    if (inShard(r, def.shard)) runs.push_back(&r);
  if (def.jobs < 1 || def.jobs > kMaxJobs)
    throw InputError("--jobs: must be in [1, " + std::to_string(kMaxJobs) + "], got " + std::to_string(def.jobs));
  // the reference's rows, read and checked before anything is written
  std::map<std::string, Json> reference;  // key -> row
  std::vector<Json> logged;  // rows of the log, old and new (relative limits read the reference's)
  if (!def.reference_path.empty()) {
    logged = referenceRows(spec, def.size, def.reference_path);
    for (const Json& row : logged) reference.emplace(row["key"].get<std::string>(), row);
    applyReferenceTimes(all, referenceTimes(spec, logged));
  }
  Json header = makeHeader(spec, def.spec_path, def.size, def.shard, runs.size());
  if (!def.reference_path.empty()) header["reference"] = def.reference_path;
  // how the machine was shared: times of time-limited runs depend on it
  const unsigned cores = std::thread::hardware_concurrency();
  double load[3] = {0, 0, 0};
  header["jobs"] = def.jobs;
  header["cores"] = cores;
  header["load_average"] = ::getloadavg(load, 3) == 3 ? Json::array({load[0], load[1], load[2]}) : Json(nullptr);
  // every run plans under a time limit: runs that share a core plan less than they would
  // alone, whether the other process on it is a job of this sweep or someone else's
  const bool have_load = header["load_average"].is_array();
  if (cores > 0 && static_cast<unsigned>(def.jobs) > cores)
    messages << "bench: warning: " << def.jobs << " jobs on " << cores
             << " cores: time-limited runs share cores, so they plan less than they would alone\n";
  else if (cores > 0 && def.jobs > 1 && have_load && def.jobs + load[0] > cores + 0.5)
    messages << "bench: warning: " << def.jobs << " jobs on " << cores << " cores with a load of "
             << load[0] << " already: time-limited runs share cores with other processes, so they "
             << "plan less than they would alone\n";
  SweepResult result;
  result.runs_in_shard = runs.size();

  // One writer per log: the lock is held from here to the end of the sweep.
  std::optional<LogFile> log;
  std::set<std::string> done;
  if (!def.log_path.empty()) {
    const std::string& out = def.log_path;
    log.emplace(out);
    const std::string text = log->readAll();
    if (text.find('\n') == std::string::npos) {
      // new, or a sweep killed before its header was whole; anything else is someone's file
      if (!isTornHeader(text))
        throw InputError(out + ": is not a bench log (nor empty); remove it or choose another -o");
      log->reset(header);
    } else {
      const Log old = parseLog(text, out);
      for (const char* field : {"spec", "size", "shard"})
        if (old.header[field] != header[field])
          throw InputError(out + ": is a log of another sweep (header." + field +
                           " differs); remove it or choose another -o");
      checkRows(old, all, def.shard, out);
      for (const Json& row : old.rows) {
        const std::string key = row["key"].get<std::string>();
        const auto ref = reference.find(key);
        if (ref != reference.end() && ref->second != row)
          throw InputError(out + ": its row of the reference's run " + key + " differs from " +
                           def.reference_path + "'s (another reference); remove it or choose " +
                           "another -o");
        done.insert(key);
        if (isFailure(row)) ++result.failed;
      }
      // with a reference log its rows hold every reference time; else the log's own
      if (spec.relative_limits && reference.empty()) logged = old.rows;
      result.resumed = done.size();
      if (old.torn_tail) messages << "bench: " << out << ": dropped a torn last line; resuming\n";
      log->truncate(old.whole_bytes);
    }
  } else {
    stream << header.dump() << "\n" << std::flush;
  }

  // the reference's rows of this shard from the reference log, in the sweep's order
  const auto write = [&](const Json& row) {
    if (log)
      log->append(row);
    else
      stream << row.dump() << "\n" << std::flush;
    if (isFailure(row)) ++result.failed;
  };
  for (const RunDef* r : runs) {
    const auto ref = reference.find(r->key);
    if (ref == reference.end() || done.count(r->key)) continue;
    write(ref->second);
    done.insert(r->key);
    ++result.from_reference;
  }

  std::optional<StopOnSignals> stop;
  if (def.stop_on_signals) stop.emplace();
  const auto stopping = [&]() -> std::string {
    if (stop && StopOnSignals::signal() != 0)
      return std::string("the sweep got ") + strsignal(StopOnSignals::signal());
    if (!result.stopped.empty()) return result.stopped;
    if (def.stop_requested) result.stopped = def.stop_requested();
    return result.stopped;
  };
  // relative limits: the reference's runs first, since their mean times are the others' limits
  std::vector<const RunDef*> first, relative;
  for (const RunDef* r : runs)
    if (!done.count(r->key)) (r->time_multiple > 0 ? relative : first).push_back(r);
  // one thread forks and watches every child (run.h says why), and is the one writer of the
  // log, the stream and the counts
  const auto run = [&](const std::vector<const RunDef*>& todo) {
    runIsolatedPool(
        spec, todo, def.jobs, log ? log->fd() : -1, stopping,
        [&](const RunDef& r, const Json& row) {
          if (isInterrupted(row)) {
            ++result.interrupted;
            messages << "bench: run " << r.key << " interrupted ("
                     << row["message"].get<std::string>()
                     << "); not logged, a resume runs it again\n";
          } else {
            write(row);
            ++result.ran;
            if (spec.relative_limits) logged.push_back(row);
          }
          if (def.on_run) def.on_run(r, row, result);
        });
  };
  run(first);
  if (!relative.empty() && stopping().empty()) {
    if (result.interrupted > 0) {
      messages
          << "bench: the reference's runs were interrupted; a resume runs them, then the others\n";
    } else {
      applyReferenceTimes(all, referenceTimes(spec, logged));
      run(relative);
    }
  }
  result.stop_signal = stop ? StopOnSignals::signal() : 0;
  return result;
}

}  // namespace rearrange::bench
