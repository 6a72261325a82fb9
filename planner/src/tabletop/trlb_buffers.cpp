// Lazy buffer allocation of TRLB: sample buffer poses segment by segment, step by step.
#include "tabletop/trlb_buffers.h"

#include <algorithm>

namespace rearrange::tabletop {
namespace {

// uniformIndex(rng, N) of rng.h, the same draws and result, with N a constant: its two 64-bit
// divisions (tens of cycles each) become multiplications
template <std::uint64_t N>
std::uint64_t indexBelow(Rng& rng) {
  constexpr std::uint64_t limit = UINT64_MAX - UINT64_MAX % N;
  std::uint64_t x;
  do x = rng();
  while (x >= limit);
  return x % N;
}

std::uint64_t smallIndex(Rng& rng, std::uint64_t n) {
  switch (n) {
    case 2: return indexBelow<2>(rng);
    case 3: return indexBelow<3>(rng);
    case 4: return indexBelow<4>(rng);
    case 5: return indexBelow<5>(rng);
    case 6: return indexBelow<6>(rng);
    case 7: return indexBelow<7>(rng);
    case 8: return indexBelow<8>(rng);
    default: return uniformIndex(rng, n);
  }
}

// shuffle() of rng.h, the same permutation: a buffer set is a few objects, shuffled each round
void shuffleFew(std::vector<int>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[smallIndex(rng, i)]);
}

}  // namespace

BufferAllocator::Outcome BufferAllocator::execute(
    const Table& table, const std::vector<double>& radii, const Arrangement& from,
    const Arrangement& to, const std::vector<PrimitiveStep>& steps, const BufferParams& params,
    Rng& rng, const Termination& stop, std::vector<Move>& moves, Arrangement& reached) {
  const std::size_t n = radii.size();
  table_ = &table;
  radii_ = &radii;
  to_ = &to;
  steps_ = &steps;
  params_ = &params;
  rng_ = &rng;
  stop_ = &stop;
  cur_ = &reached;
  reached.assign(from.begin(), from.end());
  at_start_.assign(n, 1);
  in_buffer_.assign(n, 0);
  buffered_in_segment_.assign(n, 0);
  if (obstacles_.size() < n) obstacles_.resize(n);
  pose_.resize(n);
  candidate_.resize(n);
  checked_.resize(n);

  std::size_t i = 0;
  while (i < steps.size()) {
    const PrimitiveStep& first = steps[i];
    if (!first.to_buffer) {
      // outside a segment every blocker has left and no buffer is occupied: the goal is free
      moves.push_back({first.object, reached[first.object], to[first.object]});
      reached[first.object] = to[first.object];
      ++i;
      continue;
    }
    // the segment lasts until its buffers are empty again
    std::size_t end = i;
    int open = 0;
    for (; end < steps.size(); ++end) {
      const PrimitiveStep& s = steps[end];
      if (s.to_buffer) {
        buffered_in_segment_[s.object] = 1;
        ++open;
      } else if (buffered_in_segment_[s.object]) {
        --open;
      }
      if (open == 0) break;
    }
    end = std::min(end + 1, steps.size());
    const long fail = allocateSegment(i, end);
    for (std::size_t t = i; t < end; ++t) buffered_in_segment_[steps[t].object] = 0;
    if (fail < 0) return Outcome::kStopped;
    // execute what could be allocated; buffer poses are the last committed ones, valid for the
    // whole time each object sits there
    for (std::size_t t = i; t < static_cast<std::size_t>(fail); ++t) {
      const int o = steps[t].object;
      const Vec2 target = steps[t].to_buffer ? pose_[o] : to[o];
      moves.push_back({o, reached[o], target});
      reached[o] = target;
    }
    if (static_cast<std::size_t>(fail) < end) return Outcome::kPartial;
    i = end;
  }
  return Outcome::kComplete;
}

long BufferAllocator::allocateSegment(std::size_t begin, std::size_t end) {
  const std::vector<double>& radii = *radii_;
  const Arrangement& cur = *cur_;
  const Arrangement& to = *to_;
  const std::size_t n = radii.size();
  std::fill(at_start_.begin(), at_start_.end(), 1);
  buffers_.clear();
  placed_goal_.clear();
  for (std::size_t t = begin; t < end; ++t) {
    const int o = (*steps_)[t].object;
    const bool to_buffer = (*steps_)[t].to_buffer;
    // add the constraints this step creates
    if (to_buffer) {
      in_buffer_[o] = 1;
      buffers_.push_back(o);
      pose_[o] = sampleOnTable(*table_, radii[o], *rng_);
      checked_[o] = 0;  // a raw sample, tested against nothing yet
      std::vector<Circle>& obs = obstacles_[o];
      obs.clear();
      for (std::size_t j = 0; j < n; ++j)
        if (at_start_[j] && static_cast<int>(j) != o) obs.push_back({cur[j], radii[j]});
      for (int j : placed_goal_) obs.push_back({to[j], radii[j]});
    } else {
      placed_goal_.push_back(o);
      for (int b : buffers_)
        if (b != o) obstacles_[b].push_back({to[o], radii[o]});
    }
    const int ok = sampleBuffers();
    if (ok < 0) return -1;
    if (ok == 0) {
      ++failures_;
      for (int b : buffers_) in_buffer_[b] = 0;
      return static_cast<long>(t);
    }
    // the step happens
    if (to_buffer) {
      at_start_[o] = 0;
    } else if (in_buffer_[o]) {
      in_buffer_[o] = 0;
      buffers_.erase(std::find(buffers_.begin(), buffers_.end(), o));
      for (int b : buffers_) obstacles_[b].push_back({pose_[o], radii[o]});
    } else {
      at_start_[o] = 0;
    }
  }
  for (int b : buffers_) in_buffer_[b] = 0;
  return static_cast<long>(end);
}

bool BufferAllocator::clearOf(const Vec2& p, double r, const std::vector<Circle>& obstacles,
                              std::size_t from) {
  // the count kept in a local: a member incremented in the loop is a store per test
  const Circle* const begin = obstacles.data() + from;
  const Circle* const end = obstacles.data() + obstacles.size();
  for (const Circle* c = begin; c < end; ++c)
    if (disksCollide(p, r, c->centre, c->radius)) {
      disk_tests_ += static_cast<std::uint64_t>(c - begin) + 1;
      return false;
    }
  disk_tests_ += static_cast<std::uint64_t>(end > begin ? end - begin : 0);
  return true;
}

int BufferAllocator::sampleBuffers() {
  if (buffers_.empty()) return 1;
  const std::vector<double>& radii = *radii_;
  for (int round = 0; round < params_->rounds; ++round) {
    // the clock (tens of nanoseconds a read) every 8th round, counted over calls: most calls
    // take one round
    if ((++rounds_ & 7) == 0 && stop_->shouldStopNow()) return -1;
    shuffleFew(buffers_, *rng_);
    placed_.clear();
    bool ok = true;
    for (int b : buffers_) {
      const double r = radii[b];
      const std::vector<Circle>& obs = obstacles_[b];
      // keep the pose while it stays valid (against the obstacles added since it was last
      // found clear of them, and this round's other buffers)
      const bool clear_of_obstacles = clearOf(pose_[b], r, obs, checked_[b]);
      if (clear_of_obstacles) checked_[b] = obs.size();
      if (clear_of_obstacles && clearOf(pose_[b], r, placed_)) {
        candidate_[b] = pose_[b];
        placed_.push_back({pose_[b], r});
        continue;
      }
      bool found = false;
      for (int s = 0; s < params_->samples_per_buffer; ++s) {
        const Vec2 p = sampleOnTable(*table_, r, *rng_);
        if (clearOf(p, r, obs) && clearOf(p, r, placed_)) {
          candidate_[b] = p;
          placed_.push_back({p, r});
          found = true;
          break;
        }
      }
      if (!found) {
        ok = false;
        break;
      }
    }
    if (ok) {
      for (int b : buffers_) {
        pose_[b] = candidate_[b];  // kept or a fresh sample: clear of all its obstacles
        checked_[b] = obstacles_[b].size();
      }
      return 1;
    }
  }
  return 0;
}

}  // namespace rearrange::tabletop
