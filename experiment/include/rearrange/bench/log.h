#pragma once
// Experiment logs in JSON Lines: one header line (format, version, git commit, host, CPU, base
// seed, spec, limits, shard), then one line per finished run. Rows are appended whole and
// fsync'ed one at a time, so a killed sweep leaves a log whose only damage is a torn last line;
// reading drops that line, and a rerun resumes after the last whole row. One process writes a
// log at a time: the sweep holds an exclusive lock on it (flock) from start to end.
#include <cstdint>
#include <string>
#include <vector>

#include "rearrange/bench/spec.h"

namespace rearrange::bench {

constexpr const char* kLogFormat = "rearrange-bench/1";

struct Log {
  Json header;
  std::vector<Json> rows;
  std::vector<std::size_t> row_lines;  // 1-based line of each row, for messages
  std::uint64_t whole_bytes = 0;       // length of the file up to the end of its last whole line
  bool torn_tail = false;              // the file went on past that with a partial line
};

// The header of a new log for `spec` at `size`, run as `shard` (count 1: the whole sweep).
Json makeHeader(const Spec& spec, const std::string& spec_path, const std::string& size,
                const Shard& shard, std::size_t runs_in_log);

// Parses a log's text; `what` names it in messages ("PATH:LINE: FIELD: problem"). A partial
// last line is dropped (torn_tail); any other bad line, a row without a non-negative integer
// `index`, a string `key` and a string `status`, is an InputError.
Log parseLog(const std::string& text, const std::string& what);
Log readLog(const std::string& path);

// Checks every row of `log` against the sweep it claims to belong to: its index is a run of
// `runs` (the whole sweep, enumerateRuns order) inside `shard`, its key is that run's key, and
// no run appears twice. Throws InputError naming `what`, the line and the field.
void checkRows(const Log& log, const std::vector<RunDef>& runs, const Shard& shard,
               const std::string& what);

// True for an empty text or the start of a header line cut short (a sweep killed while writing
// it), which a new sweep may overwrite; any other text without a newline is not ours.
bool isTornHeader(const std::string& text);

// The shard a header says it is ("I/N"), checked.
Shard headerShard(const Json& header, const std::string& what);

// A log held for writing: opened (created when absent) and locked exclusively until
// destroyed. A second holder is refused with an InputError naming the holder's pid.
class LogFile {
 public:
  explicit LogFile(const std::string& path);
  ~LogFile();
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;

  std::string readAll() const;
  // Starts the log afresh with its header line (the file was empty or held only a torn header).
  void reset(const Json& header);
  // Cuts the file to `whole_bytes` (drops a torn tail).
  void truncate(std::uint64_t whole_bytes);
  // One write() and an fsync per row.
  void append(const Json& row);
  int fd() const { return fd_; }

 private:
  void writeLine(const std::string& line);
  std::string path_;
  int fd_ = -1;
};

// One log from several (the shards of one sweep): same spec and base seed required, every row
// checked against the sweep, rows in the sweep's order, a run present twice kept once.
// Returns the runs of the sweep not in any log.
struct Merged {
  Json header;
  std::vector<Json> rows;
  std::size_t missing = 0;
};
Merged mergeLogs(const std::vector<Log>& logs, const std::vector<std::string>& paths);

std::string logText(const Json& header, const std::vector<Json>& rows);

}  // namespace rearrange::bench
