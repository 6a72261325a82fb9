#pragma once
// Animations encoded frame by frame as they are rendered, so memory does not grow with their
// length: an animated GIF (giflib) and an H.264 MP4 through the ffmpeg program. Each writes to a
// hidden temporary file beside its target and puts it in place at finish() as every output is
// (rearrange::OutputFile: links written through, FIFOs and devices written directly); destroyed
// unfinished (an error, an exception) it removes the temporary file, so a failure never leaves
// a partial file.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/render/image.h"

namespace rearrange::render {

// Each frame gets its own palette, median-cut quantised to 256 colours. The bytes depend only on
// the frames and the rate.
class GifStreamWriter {
 public:
  GifStreamWriter(std::string path, double frames_per_second);
  ~GifStreamWriter();
  GifStreamWriter(const GifStreamWriter&) = delete;
  GifStreamWriter& operator=(const GifStreamWriter&) = delete;

  // Encodes the frame now (the first one creates the temporary file). Every frame must have the
  // first one's size (std::invalid_argument); InputError when the file cannot be written.
  void add(const Image& frame);
  // Writes the trailer and renames the file into place; false, writing nothing, without frames.
  bool finish();

  std::size_t frames() const { return frames_; }
  double framesPerSecond() const { return fps_; }
  const std::string& path() const { return path_; }

 struct Encoder;  // giflib's side of the writer (animation.cpp)

 private:
  void open(int width, int height);
  void discard();

  std::string path_;
  double fps_;
  std::size_t frames_ = 0;
  int width_ = 0, height_ = 0;
  std::unique_ptr<Encoder> enc_;
};

// Pipes raw RGB frames to ffmpeg, started at the first frame, when ffmpeg is installed; without
// it every call does nothing and finish() returns false.
class Mp4StreamWriter {
 public:
  Mp4StreamWriter(std::string path, double frames_per_second);
  ~Mp4StreamWriter();
  Mp4StreamWriter(const Mp4StreamWriter&) = delete;
  Mp4StreamWriter& operator=(const Mp4StreamWriter&) = delete;

  bool enabled() const { return enabled_; }
  void add(const Image& frame);
  // True when the file was written; throws std::runtime_error when ffmpeg failed.
  bool finish();

 private:
  void stop();

  std::string path_, tmp_;
  double fps_;
  bool enabled_;
  bool failed_ = false;
  int width_ = 0, height_ = 0;
  std::FILE* pipe_ = nullptr;
};

}  // namespace rearrange::render
