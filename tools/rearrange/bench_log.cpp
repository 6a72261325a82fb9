#include "bench_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>

#include "rearrange/common/file_io.h"

#ifndef REARRANGE_GIT_COMMIT
#define REARRANGE_GIT_COMMIT "unknown"
#endif
#ifndef REARRANGE_VERSION
#define REARRANGE_VERSION "unknown"
#endif

namespace rearrange::cli::bench {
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
              {"version", REARRANGE_VERSION},
              {"git_commit", REARRANGE_GIT_COMMIT},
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

Log readLog(const std::string& path) {
  const std::string text = readFile(path);
  Log log;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    ++line_no;
    const std::string what = path + ":" + std::to_string(line_no);
    if (end == std::string::npos) {  // no newline: a write cut short
      log.torn_tail = true;
      break;
    }
    const Json j = Json::parse(text.substr(pos, end - pos), nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("type"))
      throw InputError(what + ": not a log line (a JSON object with \"type\")");
    if (line_no == 1) {
      if (j["type"] != "header" || j.value("format", "") != kLogFormat)
        throw InputError(what + ": not a " + std::string(kLogFormat) + " header");
      log.header = j;
    } else if (j["type"] == "run" && j.contains("index") && j.contains("key")) {
      log.rows.push_back(j);
    } else {
      throw InputError(what + ": expected a run row");
    }
    pos = end + 1;
    log.whole_bytes = pos;
  }
  if (log.header.is_null()) throw InputError(path + ": empty log (no header line)");
  return log;
}

LogAppender::LogAppender(const std::string& path, std::uint64_t whole_bytes) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) syscallFailed(path, "open for appending");
  if (::ftruncate(fd_, static_cast<off_t>(whole_bytes)) != 0) syscallFailed(path, "truncate");
}

LogAppender::~LogAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void LogAppender::append(const Json& row) {
  const std::string line = row.dump() + "\n";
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
  std::map<std::size_t, Json> by_index;
  Json shards = Json::array();
  for (std::size_t i = 0; i < logs.size(); ++i) {
    const Json& h = logs[i].header;
    for (const char* field : {"spec", "base_seed", "size", "runs_total"})
      if (h[field] != first[field])
        throw InputError(paths[i] + ": header." + field + " differs from " + paths[0] +
                         "'s (another sweep)");
    shards.push_back(h["shard"]);
    for (const Json& row : logs[i].rows) {
      const std::size_t index = row["index"].get<std::size_t>();
      auto [it, fresh] = by_index.emplace(index, row);
      if (!fresh && it->second["key"] != row["key"])
        throw InputError(paths[i] + ": run " + std::to_string(index) +
                         " has another key than in an earlier log");
    }
  }
  Merged m;
  m.header = first;
  m.header["shard"] = "1/1";
  m.header["merged_shards"] = shards;
  m.header["runs_in_log"] = first["runs_total"];
  for (auto& [index, row] : by_index) m.rows.push_back(std::move(row));
  m.missing = first["runs_total"].get<std::size_t>() - m.rows.size();
  return m;
}

std::string logText(const Json& header, const std::vector<Json>& rows) {
  std::string text = header.dump() + "\n";
  for (const Json& row : rows) text += row.dump() + "\n";
  return text;
}

}  // namespace rearrange::cli::bench
