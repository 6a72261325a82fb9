#include "rearrange/robots/data_directory.h"

#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

namespace rearrange::robots {
namespace {

// Function-local, so a program's static initialiser (the package's hook) may set it before
// this file's globals would exist.
struct SetDirectory {
  std::mutex mutex;
  std::string path;
};
SetDirectory& setDirectory() {
  static SetDirectory d;
  return d;
}

bool hasModels(const std::string& dir) {
  struct stat st {};
  return !dir.empty() && ::stat((dir + "/robots").c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::string executableDirectory() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  const std::string exe(buf, static_cast<std::size_t>(n));
  return exe.substr(0, exe.find_last_of('/'));
}

}  // namespace

void setDataDirectory(const std::string& path) {
  SetDirectory& d = setDirectory();
  const std::lock_guard<std::mutex> lock(d.mutex);
  d.path = path;
}

std::string dataDirectory() {
  if (const char* env = std::getenv("REARRANGE_DATA_DIR"); env && *env) {
    if (hasModels(env)) return env;
    throw std::runtime_error(std::string("REARRANGE_DATA_DIR=") + env + " holds no robots/ folder");
  }
  std::string set;
  {
    SetDirectory& d = setDirectory();
    const std::lock_guard<std::mutex> lock(d.mutex);
    set = d.path;
  }
  if (hasModels(set)) return set;
  const std::string beside = executableDirectory() + "/../share/rearrange";
  if (hasModels(beside)) return beside;
  throw std::runtime_error("rearrange data (robot models) not found: set REARRANGE_DATA_DIR to the "
                           "share/rearrange folder of an installed tree (looked in " +
                           (set.empty() ? std::string() : set + ", ") + beside + ")");
}

}  // namespace rearrange::robots
