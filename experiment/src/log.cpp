#include "rearrange/bench/log.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "rearrange/common/build_info.h"
#include "rearrange/common/file_io.h"


namespace rearrange::bench {
namespace {

std::string hostName() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? buf : "unknown";
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      return colon == std::string::npos ? line
                                        : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void syscallFailed(const std::string& path, const char* what) {
  throw InputError(path + ": cannot " + what + ": " + std::strerror(errno));
}

}  // namespace

Json makeHeader(const Spec& spec, const std::string& spec_path, const std::string& size,
                const Shard& shard, std::size_t runs_in_log) {
  return Json{{"type", "header"},
              {"format", kLogFormat},
              {"version", version()},
              {"git_commit", gitCommit()},
              {"host", hostName()},
              {"cpu", cpuModel()},
              {"started", utcNow()},
              {"base_seed", spec.base_seed},
              {"spec_path", spec_path},
              {"size", size},
              {"spec", spec.resolved},
              {"limits",
               {{"time_limit_s", spec.time_limits_s},
                {"iterations", spec.iterations ? Json(*spec.iterations) : Json(nullptr)}}},
              {"shard", std::to_string(shard.index) + "/" + std::to_string(shard.count)},
              {"runs_total", enumerateRuns(spec).size()},
              {"runs_in_log", runs_in_log}};
}

Log parseLog(const std::string& text, const std::string& what) {
  Log log;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    ++line_no;
    const std::string where = what + ":" + std::to_string(line_no);
    if (end == std::string::npos) {  // no newline: a write cut short
      log.torn_tail = true;
      break;
    }
    Json j;
    try {
      j = parseJson(text.substr(pos, end - pos), where);
    } catch (const InputError&) {
      throw InputError(where + ": not a log line (a JSON object with \"type\")");
    }
    if (!j.is_object() || !j.contains("type"))
      throw InputError(where + ": not a log line (a JSON object with \"type\")");
    if (line_no == 1) {
      if (j["type"] != "header" || !j.contains("format") || j["format"] != kLogFormat)
        throw InputError(where + ": not a " + std::string(kLogFormat) + " header");
      log.header = j;
    } else if (j["type"] == "run") {
      const Json& index = j.contains("index") ? j["index"] : Json();
      if (!index.is_number_unsigned())
        throwFieldValue(where + ": index", "must be a non-negative integer", index);
      if (!j.contains("key") || !j["key"].is_string())
        throwFieldValue(where + ": key", "must be a string", j.value("key", Json()));
      if (!j.contains("status") || !j["status"].is_string())
        throwFieldValue(where + ": status", "must be a string", j.value("status", Json()));
      log.rows.push_back(std::move(j));
      log.row_lines.push_back(line_no);
    } else {
      throw InputError(where + ": expected a run row (\"type\": \"run\")");
    }
    pos = end + 1;
    log.whole_bytes = pos;
  }
  if (log.header.is_null()) throw InputError(what + ": empty log (no header line)");
  // the fields resume and merge compare
  for (const char* field : {"spec", "size", "shard", "base_seed", "runs_total"})
    if (!log.header.contains(field)) throwField(what + ":1: " + field, "is missing from the header");
  if (!log.header["runs_total"].is_number_unsigned())
    throwFieldValue(what + ":1: runs_total", "must be a non-negative integer", log.header["runs_total"]);
  return log;
}

Log readLog(const std::string& path) { return parseLog(readFile(path), path); }

bool isTornHeader(const std::string& text) {
  // makeHeader() writes these fields first, so every header line starts with this
  const std::string start = std::string(R"({"type":"header","format":")") + kLogFormat + "\"";
  return text.size() <= start.size() ? start.compare(0, text.size(), text) == 0
                                     : text.compare(0, start.size(), start) == 0;
}

Shard headerShard(const Json& header, const std::string& what) {
  const Json& s = header["shard"];
  if (!s.is_string()) throwFieldValue(what + ":1: shard", "must be \"I/N\"", s);
  try {
    return parseShard(s.get<std::string>());
  } catch (const InputError&) {
    throwFieldValue(what + ":1: shard", "must be \"I/N\" with 1 <= I <= N", s);
  }
}

void checkRows(const Log& log, const std::vector<RunDef>& runs, const Shard& shard,
               const std::string& what) {
  std::map<std::string, std::size_t> line_of_key;
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const Json& row = log.rows[i];
    const std::string where = what + ":" + std::to_string(log.row_lines[i]);
    const std::uint64_t index = row["index"].get<std::uint64_t>();
    const std::string key = row["key"].get<std::string>();
    if (index >= runs.size())
      throwFieldValue(where + ": index", "must be below the sweep's " + std::to_string(runs.size()) + " runs",
                      row["index"]);
    if (runs[index].key != key)
      throwFieldValue(where + ": key", "is not run " + std::to_string(index) + " of the sweep (" +
                                           Json(runs[index].key).dump() + ")",
                      row["key"]);
    if (!inShard(runs[index], shard))
      throwFieldValue(where + ": index", "is not in the log's shard", row["index"]);
    const auto [it, fresh] = line_of_key.emplace(key, log.row_lines[i]);
    if (!fresh)
      throwFieldValue(where + ": key", "appears twice (also line " + std::to_string(it->second) + ")",
                      row["key"]);
  }
}

namespace {

// The pid holding a flock on the file (from /proc/locks), or 0 when it cannot be told.
long flockHolder(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return 0;
  std::ifstream in("/proc/locks");
  std::string line;
  while (std::getline(in, line)) {
    // "1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF"
    std::istringstream words(line);
    std::string id, kind, mode, access, dev_ino;
    long pid = 0;
    if (!(words >> id >> kind >> mode >> access >> pid >> dev_ino) || kind != "FLOCK") continue;
    unsigned major_dev = 0, minor_dev = 0;
    unsigned long long ino = 0;
    if (std::sscanf(dev_ino.c_str(), "%x:%x:%llu", &major_dev, &minor_dev, &ino) != 3) continue;
    if (ino == st.st_ino && major_dev == major(st.st_dev) && minor_dev == minor(st.st_dev))
      return pid;
  }
  return 0;
}

}  // namespace

LogFile::LogFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) syscallFailed(path, "open");
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path + ": a log must be a regular file");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const long holder = flockHolder(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) {
      errno = err;
      syscallFailed(path, "lock");
    }
    throw InputError(path + ": is being written by another process" +
                     (holder > 0 ? " (pid " + std::to_string(holder) + ")" : std::string()) +
                     "; one bench writes a log at a time");
  }
}

LogFile::~LogFile() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

std::string LogFile::readAll() const {
  std::string text;
  char buf[65536];
  for (off_t at = 0;;) {
    const ssize_t got = ::pread(fd_, buf, sizeof buf, at);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) syscallFailed(path_, "read");
    if (got == 0) return text;
    text.append(buf, static_cast<std::size_t>(got));
    at += got;
  }
}

void LogFile::truncate(std::uint64_t whole_bytes) {
  if (::ftruncate(fd_, static_cast<off_t>(whole_bytes)) != 0) syscallFailed(path_, "truncate");
  if (::lseek(fd_, 0, SEEK_END) < 0) syscallFailed(path_, "seek");
}

void LogFile::reset(const Json& header) {
  truncate(0);
  writeLine(header.dump() + "\n");
}

void LogFile::append(const Json& row) { writeLine(row.dump() + "\n"); }

void LogFile::writeLine(const std::string& line) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t w = ::write(fd_, line.data() + done, line.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) syscallFailed(path_, "append");
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd_) != 0) syscallFailed(path_, "fsync");
}

Merged mergeLogs(const std::vector<Log>& logs, const std::vector<std::string>& paths) {
  if (logs.empty()) throw InputError("merge: no logs given");
  const Json& first = logs.front().header;
  // the sweep as its first header describes it; every row of every log must be one of its runs
  std::vector<RunDef> runs;
  try {
    runs = enumerateRuns(specFromJson(first["spec"], ""));
  } catch (const InputError& e) {
    throw InputError(paths[0] + ":1: spec." + e.what());
  }
  std::map<std::size_t, Json> by_index;
  Json shards = Json::array();
  for (std::size_t i = 0; i < logs.size(); ++i) {
    const Json& h = logs[i].header;
    for (const char* field : {"spec", "base_seed", "size", "runs_total"})
      if (h[field] != first[field])
        throw InputError(paths[i] + ": header." + field + " differs from " + paths[0] +
                         "'s (another sweep)");
    checkRows(logs[i], runs, headerShard(h, paths[i]), paths[i]);
    shards.push_back(h["shard"]);
    for (const Json& row : logs[i].rows) by_index.emplace(row["index"].get<std::size_t>(), row);
  }
  Merged m;
  m.header = first;
  m.header["shard"] = "1/1";
  m.header["merged_shards"] = shards;
  m.header["runs_total"] = runs.size();
  m.header["runs_in_log"] = runs.size();
  for (auto& [index, row] : by_index) m.rows.push_back(std::move(row));
  m.missing = runs.size() - m.rows.size();
  return m;
}

std::string logText(const Json& header, const std::vector<Json>& rows) {
  std::string text = header.dump() + "\n";
  for (const Json& row : rows) text += row.dump() + "\n";
  return text;
}

}  // namespace rearrange::bench
