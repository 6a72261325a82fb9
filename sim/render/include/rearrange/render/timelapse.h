#pragma once
// The evidence animation as a time-lapse GIF: by default at most 20 s long and at most 3 MB
// however long the episode, with a caption (the step counter and the action) on every frame.
//
// Frames come at the animation's rate (frames per simulated second) with their simulated time
// and caption. They are kept zlib-compressed, at most max_frames of them: when one more would be
// kept, every other one is dropped and from then on only every second frame due is kept (so the
// kept frames stay evenly spaced and memory stays bounded whatever the length); the last frame
// is always kept. At finish() the GIF is encoded in memory: frame i is shown at
// (t_i - t_0) / speedup, where speedup is the definition's or, when that is 0, the smallest
// factor >= 1 that fits the episode into max_seconds; frames closer than 2 centiseconds (the
// shortest delay browsers honour) to the one before are merged into it. Each frame after the
// first holds only the rectangle that changed, unchanged pixels transparent; when the file
// would exceed max_bytes, every frame is scaled down (area averaging) and the GIF encoded again.
// The caption is drawn after scaling, so it stays legible. The file is written atomically
// (rearrange::OutputFile); nothing is written without frames. The bytes depend only on the
// frames, their times and captions, and the definition.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/render/image.h"

namespace rearrange::render {

class TextPainter;

struct TimelapseDef {
  double fps = 10;                     // frames per simulated second given to add()
  double speedup = 0;                  // simulated seconds per GIF second; 0: fit max_seconds
  double max_seconds = 20;             // [s] the GIF's length when speedup is 0
  std::size_t max_bytes = 3'000'000;   // the file's size
  std::size_t max_frames = 240;        // frames kept (max_frames / 2 to max_frames, and the last)
};

// Which frames a time-lapse keeps, from their count alone (the halving described above), so a
// producer can tell before it renders a frame whether the GIF will show it.
class TimelapseSchedule {
 public:
  explicit TimelapseSchedule(std::size_t max_frames) : max_frames_(max_frames) {}
  // Counts the next frame due; true when it is kept (it may still go in a later halving).
  bool next();
  std::size_t stride() const { return stride_; }

 private:
  std::size_t max_frames_, seen_ = 0, stride_ = 1, kept_ = 0;
};

// The caption on a light band along the top of the image, as large as fits (8 to 18 px).
void drawCaption(TextPainter& text, Image& image, const std::string& caption);

// What finish() wrote.
struct TimelapseResult {
  int width = 0, height = 0, frames = 0;
  int duration_cs = 0;  // the sum of the frame delays [1/100 s]
  double speedup = 1;   // simulated seconds per GIF second
  std::size_t bytes = 0;
};

class TimelapseGif {
 public:
  // Throws std::invalid_argument for a definition out of range (fps and max_seconds positive,
  // speedup >= 0, max_frames >= 2).
  TimelapseGif(std::string path, TimelapseDef def);

  // Every frame must have the first one's size (std::invalid_argument); times must not decrease.
  void add(const Image& frame, double time, std::string caption);
  // A frame due that the producer did not render because the schedule drops it (never the first,
  // never one the GIF keeps: std::logic_error). Should it be the last frame due, its image must
  // come through addTail() before finish().
  void skip(double time, std::string caption);
  // The image of the frame skipped last, when no frame was added after it.
  void addTail(const Image& frame);
  // Encodes and writes the file; false, writing nothing, without frames. InputError when the
  // file cannot be written.
  bool finish(TextPainter& text);

  const std::string& path() const { return path_; }
  const TimelapseResult& result() const { return result_; }

 private:
  struct Kept {
    double time = 0;
    std::string caption;
    std::vector<std::uint8_t> compressed;  // zlib of the RGB bytes
  };
  Kept keep(const Image& frame, double time, std::string caption) const;
  std::vector<std::uint8_t> encode(const std::vector<Kept>& frames, double speedup, int width, int height,
                                   TextPainter& text, TimelapseResult& result) const;

  std::string path_;
  TimelapseDef def_;
  int width_ = 0, height_ = 0;
  TimelapseSchedule schedule_;
  bool started_ = false;
  std::vector<Kept> kept_;
  // the latest frame not kept, so that the last frame due is always in the GIF
  std::optional<Image> tail_;
  bool tail_skipped_ = false;  // the tail was skipped: its image comes through addTail()
  double tail_time_ = 0;
  std::string tail_caption_;
  TimelapseResult result_;
};

}  // namespace rearrange::render
