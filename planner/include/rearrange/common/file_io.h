#pragma once
// Output files never destroy what is at their path. A regular file (or nothing) is replaced
// atomically: the content goes to a hidden temporary file beside it, is fsync'ed and renamed into
// place, so a failure (or a kill) never leaves a partial file. A symbolic link is followed and
// its final target replaced the same way (the link stays a link). A FIFO or character device is
// written to directly, without rename (the node stays what it is); a FIFO without a reader is
// refused rather than waited on. Directories, block devices and sockets are refused.
#include <cstddef>
#include <string>
#include <vector>

namespace rearrange {

// One output being written. Nothing appears at the path until commit(); destroying an
// uncommitted OutputFile removes its temporary file. All errors are InputError("PATH: cannot
// write: REASON").
class OutputFile {
 public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(const void* data, std::size_t size);
  void write(const std::string& text) { write(text.data(), text.size()); }
  // Makes the content visible at the path (fsync + rename, or close for a direct output).
  void commit();

  // The path whose inode receives the content (the final target of a symbolic link).
  const std::string& target() const { return target_; }
  bool direct() const { return direct_; }

 private:
  void fail(int err) const;

  std::string path_, target_, temp_;
  int fd_ = -1;
  bool direct_ = false;
};

// Writes `content` to `path` as OutputFile does.
void writeOutputFile(const std::string& path, const std::string& content);

// True when both paths exist and name the same file (same device and inode, links followed).
bool sameFile(const std::string& a, const std::string& b);

// Throws InputError("FLAG: PATH is also an input (INPUT); writing it would destroy that
// input") when `output` is the same file as one of `inputs`.
void refuseOutputOverInput(const std::string& flag, const std::string& output,
                           const std::vector<std::string>& inputs);

// Whole-file read; throws InputError("PATH: cannot read: REASON").
std::string readFile(const std::string& path);

}  // namespace rearrange
