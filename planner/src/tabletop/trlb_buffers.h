#pragma once
// TRLB's lazy buffer allocation: a primitive plan is split into segments during which at least
// one object sits in a buffer. Within a segment the buffer poses are sampled step by step: each
// buffered object must stay clear of everything that coexists with it while it is there
// (objects not yet moved, goals reached meanwhile, the other buffers). A pose is kept while it
// stays valid, otherwise resampled uniformly on the table; the whole set is retried a bounded
// number of times. When a step cannot be given buffers, the steps before it are executed and
// the plan ends there, at an intermediate arrangement.
#include <cstdint>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/sampling.h"
#include "tabletop/trlb_primitive.h"

namespace rearrange::tabletop {

// One pick-and-place by object index (not id).
struct Move {
  int object = 0;
  Vec2 from{0, 0};
  Vec2 to{0, 0};
};

struct BufferParams {
  int samples_per_buffer = 11;  // fresh samples per buffer and round before the round fails
  int rounds = 100;             // retries of the whole buffer set per step
};

class BufferAllocator {
 public:
  enum class Outcome { kComplete, kPartial, kStopped };

  // Executes steps from `from` toward `to` (both arrangements of radii.size() objects),
  // appending the moves made to `moves` and leaving the arrangement reached in `reached`.
  // kPartial: allocation failed at some step and the plan stopped before it; kStopped:
  // stop.shouldStopNow() interrupted it (moves and reached are then partial too).
  Outcome execute(const Table& table, const std::vector<double>& radii, const Arrangement& from,
                  const Arrangement& to, const std::vector<PrimitiveStep>& steps,
                  const BufferParams& params, Rng& rng, const Termination& stop,
                  std::vector<Move>& moves, Arrangement& reached);

  // Steps whose buffers could not be allocated, since construction.
  std::uint64_t failures() const { return failures_; }
  // Disk tests of sampled and kept buffer poses since construction (a work counter).
  std::uint64_t diskTests() const { return disk_tests_; }

 private:
  // Allocates buffers for steps[begin, end); returns the index of the first step that failed
  // (end when all succeeded), or -1 when stopped.
  long allocateSegment(std::size_t begin, std::size_t end);
  // One step's sampling: every current buffer gets a valid pose, or false after all rounds.
  int sampleBuffers();  // 1 ok, 0 failed, -1 stopped

  // per-call context
  const Table* table_ = nullptr;
  const std::vector<double>* radii_ = nullptr;
  const Arrangement* to_ = nullptr;
  const std::vector<PrimitiveStep>* steps_ = nullptr;
  const BufferParams* params_ = nullptr;
  Rng* rng_ = nullptr;
  const Termination* stop_ = nullptr;
  Arrangement* cur_ = nullptr;

  std::uint64_t failures_ = 0;
  std::uint64_t disk_tests_ = 0;
  std::uint64_t rounds_ = 0;  // sampling rounds since construction (when to poll the clock)
  // collidesWithAny, counting the tests made
  bool clearOf(const Vec2& p, double r, const std::vector<Circle>& obstacles, std::size_t from = 0);
  std::vector<char> at_start_;                  // still at its position when the segment began
  std::vector<char> in_buffer_;                 // sits in a buffer now
  std::vector<char> buffered_in_segment_;       // visits a buffer in this segment
  std::vector<int> buffers_;                    // objects in a buffer now, sampling order
  std::vector<int> placed_goal_;                // objects placed at their goal in this segment
  std::vector<std::vector<Circle>> obstacles_;  // per object: what coexists with its buffer
  std::vector<Circle> placed_;                  // buffers placed in the current round
  std::vector<Vec2> pose_, candidate_;          // per object: committed and tentative buffer pose
  // per object: its committed pose is clear of obstacles_[o][0, checked_[o]) (obstacles only
  // grow while it sits there), so keeping the pose tests only what came since
  std::vector<std::size_t> checked_;
};

}  // namespace rearrange::tabletop
