#pragma once
// The directory of one episode's evidence, shared by the tabletop and lattice recorders: it
// checks the definition and every image size, creates the directory, writes the still images
// (all at one size), paces the animation (fps frames per simulated second), keeps its frames for
// the time-lapse animation.gif (timelapse.h) and encodes each one as it comes into animation.mp4
// (when ffmpeg is installed, in real time), each with its caption, and lists every file written. Encoding (PNG, GIF, MP4) runs off the caller's thread, in order, on an
// EncodeQueue (encode_queue.h): the same bytes as encoding in place; a failure is thrown by a
// later png(), addFrame() or writeAnimation().
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/render/animation.h"
#include "rearrange/render/encode_queue.h"
#include "rearrange/render/image.h"
#include "rearrange/render/text.h"
#include "rearrange/render/timelapse.h"
#include "rearrange/tabletop/instance.h"

namespace rearrange::render {

struct EvidenceDef;
class ReplayRecorder;
struct ReplayResult;

// Three-quarter frames carry a top view of the table beside them (robot hidden, so nothing
// hides the table): this wide, as high as the frame; 0 for top-down frames (top_frames).
int besideWidth(const EvidenceDef& def, const tabletop::Table& world_table);
// The frame with the top view to its right, a 2-pixel light grey rule between them.
Image besideTopView(const Image& frame, const Image& top);

// --speedup: 0 (fit the GIF into 20 s) or a factor in (0, 1e6]; InputError naming the flag.
void checkSpeedup(double speedup);

class EvidenceFiles {
 public:
  // world_table: the table or tray as rendered (world metres); id_px_per_mm: the ID render's
  // pixels per world millimetre. Throws InputError naming the flag when a size or rate is out of
  // range, an image would be beyond image_limits.h, or the directory cannot be created; nothing
  // is created then.
  EvidenceFiles(const EvidenceDef& def, const tabletop::Table& world_table, double id_px_per_mm);

  // Every still image is written at one size (canvas.h), so the frames of a folder tile.
  void png(const std::string& name, const Image& image);
  // True (and the next frame scheduled) when an animation frame is due at this simulated time.
  bool frameDue(double time);
  // An animation frame at this simulated time; the caption (the step counter and the action) is
  // drawn along its top.
  void addFrame(const Image& image, double time, const std::string& caption);
  // The frame due at this time, rendered by `render` only when the animation shows it: the GIF
  // keeps frames by their count alone (TimelapseSchedule), so without an MP4 a frame it drops is
  // not rendered, save the last one due, which it always keeps: the `render` of a dropped
  // frame is held and called by writeAnimation() when no frame came after it.
  void offerFrame(double time, const std::string& caption, std::function<Image()> render);
  // Waits for every encode, then writes the time-lapse GIF and renames the MP4 into place;
  // nothing without frames.
  void writeAnimation();
  // What the GIF came to (after writeAnimation).
  const TimelapseResult& gif() const { return gif_.result(); }
  // summary.png: the panels (caption, image) side by side under the verdict, on the one canvas.
  void summary(TextPainter& text, const std::vector<std::pair<std::string, Image>>& panels,
               const std::string& verdict, bool success);
  // replay.html (replay.h).
  void replay(const ReplayRecorder& recorder, const ReplayResult& result);

  const std::vector<std::string>& written() const { return written_; }

 private:
  std::string directory_;
  double fps_;
  int canvas_width_ = 0, canvas_height_ = 0;
  TimelapseGif gif_;
  Mp4StreamWriter mp4_;
  TextPainter caption_text_;  // the captions' painter: used by encode jobs, then by writeAnimation
  double next_frame_time_ = 0;
  TimelapseSchedule schedule_;          // the GIF's, run ahead of the encoder on this thread
  std::function<Image()> dropped_last_;  // the frame dropped last, while no frame followed it
  std::vector<std::string> written_;
  EncodeQueue encoder_;  // last: joined before the writers it uses are destroyed
};

}  // namespace rearrange::render
