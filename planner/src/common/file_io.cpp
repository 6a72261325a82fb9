#include "rearrange/common/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "rearrange/common/input_error.h"

namespace rearrange {
namespace {

// Linux's own bound on a chain of symbolic links.
constexpr int kMaxLinkHops = 40;

std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// The path a chain of symbolic links ends at (which need not exist yet); the path itself when
// it is no link. Returns an errno value on failure, 0 on success.
int followLinks(const std::string& path, std::string& out) {
  std::string cur = path;
  for (int hop = 0; hop <= kMaxLinkHops; ++hop) {
    struct stat st {};
    if (::lstat(cur.c_str(), &st) != 0) {
      if (errno != ENOENT) return errno;
      out = cur;
      return 0;
    }
    if (!S_ISLNK(st.st_mode)) {
      out = cur;
      return 0;
    }
    char buf[PATH_MAX];
    const ssize_t n = ::readlink(cur.c_str(), buf, sizeof buf - 1);
    if (n < 0) return errno;
    const std::string link(buf, static_cast<std::size_t>(n));
    cur = link[0] == '/' ? link : directoryOf(cur) + "/" + link;
  }
  return ELOOP;
}

bool writeAll(int fd, const char* data, std::size_t left) {
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

OutputFile::OutputFile(const std::string& path) : path_(path) {
  if (path.empty()) throw InputError("output path: must not be empty");
  if (const int err = followLinks(path, target_)) fail(err);
  struct stat st {};
  const bool exists = ::stat(target_.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) fail(EISDIR);
    if (!S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode))
      throw InputError(path + ": cannot write: not a regular file, FIFO or character device");
    // A FIFO nobody reads would block forever: open without waiting, then write blocking.
    direct_ = true;
    fd_ = ::open(target_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0 && errno == ENXIO) throw InputError(path + ": cannot write: a FIFO with no reader");
    if (fd_ < 0) fail(errno);
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
    return;
  }
  // A short hidden name, so that a target name of up to NAME_MAX characters still fits.
  std::string tmpl = directoryOf(target_) + "/.rearrange-XXXXXX";
  fd_ = ::mkstemp(tmpl.data());
  if (fd_ < 0) fail(errno);
  temp_ = tmpl;
  // mkstemp creates 0600 files: a replaced file keeps its mode and owner, a new one is 0644.
  if (exists) {
    ::fchmod(fd_, st.st_mode & 07777);
    if (::fchown(fd_, st.st_uid, st.st_gid) != 0) {
      // only root may give a file away; the file then belongs to whoever wrote it
    }
  } else {
    ::fchmod(fd_, 0644);
  }
}

OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!temp_.empty()) ::unlink(temp_.c_str());
}

void OutputFile::fail(int err) const {
  throw InputError(path_ + ": cannot write: " + std::strerror(err));
}

void OutputFile::write(const void* data, std::size_t size) {
  if (fd_ < 0) throw std::logic_error("OutputFile::write after commit");
  if (!writeAll(fd_, static_cast<const char*>(data), size)) fail(errno);
}

void OutputFile::commit() {
  if (fd_ < 0) throw std::logic_error("OutputFile::commit twice");
  // a device or FIFO may not support fsync (EINVAL); a regular file must
  if (!direct_ && ::fsync(fd_) != 0) fail(errno);
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) fail(errno);
  if (direct_) return;
  if (std::rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
  temp_.clear();
}

void writeOutputFile(const std::string& path, const std::string& content) {
  OutputFile out(path);
  out.write(content);
  out.commit();
}

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void refuseOutputOverInput(const std::string& flag, const std::string& output,
                           const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs)
    if (sameFile(output, input)) {
      // a device such as /dev/stdout may well be read and written; only files are at risk
      struct stat st {};
      if (::stat(output.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) continue;
      throw InputError(flag + ": " + output + " is also an input (" + input +
                       "); writing it would destroy that input");
    }
}

std::string readFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot read: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": cannot read: not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read: I/O error");
  return ss.str();
}

}  // namespace rearrange
