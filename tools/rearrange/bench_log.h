#pragma once
// Experiment logs in JSON Lines: one header line (format, version, git commit, host, CPU, base
// seed, spec, limits, shard), then one line per finished run. Rows are appended whole and
// fsync'ed one at a time, so a killed sweep leaves a log whose only damage is a torn last line;
// reading drops that line, and a rerun resumes after the last whole row.
#include <cstdint>
#include <string>
#include <vector>

#include "bench_spec.h"

namespace rearrange::cli::bench {

constexpr const char* kLogFormat = "rearrange-bench/1";

struct Log {
  Json header;
  std::vector<Json> rows;
  std::uint64_t whole_bytes = 0;  // length of the file up to the end of its last whole line
  bool torn_tail = false;         // the file went on past that with a partial line
};

// The header of a new log for `spec` at `size`, run as `shard` (count 1: the whole sweep).
Json makeHeader(const Spec& spec, const std::string& spec_path, const std::string& size,
                const Shard& shard, std::size_t runs_in_log);

// Reads a log; a partial last line is dropped (torn_tail), any other bad line is an InputError.
Log readLog(const std::string& path);

// Appends rows to an existing log, each with one write() and an fsync.
class LogAppender {
 public:
  // Cuts the file to `whole_bytes` first (drops a torn tail).
  LogAppender(const std::string& path, std::uint64_t whole_bytes);
  ~LogAppender();
  LogAppender(const LogAppender&) = delete;
  LogAppender& operator=(const LogAppender&) = delete;
  void append(const Json& row);

 private:
  std::string path_;
  int fd_ = -1;
};

// One log from several (the shards of one sweep): same spec and base seed required, rows in the
// sweep's order, a run present twice kept once. Returns the runs of the sweep not in any log.
struct Merged {
  Json header;
  std::vector<Json> rows;
  std::size_t missing = 0;
};
Merged mergeLogs(const std::vector<Log>& logs, const std::vector<std::string>& paths);

std::string logText(const Json& header, const std::vector<Json>& rows);

}  // namespace rearrange::cli::bench
