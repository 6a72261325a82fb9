#pragma once
// Encoding off the render thread: jobs (PNG and GIF encodes of finished frames) run one at a
// time, in the order given, on one worker thread, so that rendering the next frame overlaps
// encoding the last. The queue is bounded: add() waits while `capacity` jobs are waiting, so
// memory stays bounded however fast frames come. A job's exception is kept and thrown to the
// caller by the next add() or drain() (later jobs are dropped then); destruction runs the jobs
// still waiting and joins the worker. The bytes a job writes do not depend on the thread it ran on.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace rearrange::render {

class EncodeQueue {
 public:
  explicit EncodeQueue(std::size_t capacity = 4);
  ~EncodeQueue();
  EncodeQueue(const EncodeQueue&) = delete;
  EncodeQueue& operator=(const EncodeQueue&) = delete;

  void add(std::function<void()> job);
  // Waits until every job added has run; rethrows the first failure.
  void drain();

 private:
  void work();
  void rethrow();  // with the lock held

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> jobs_;
  bool busy_ = false, stopping_ = false;
  std::exception_ptr failure_;
  std::thread worker_;  // last: started once the rest is set up
};

}  // namespace rearrange::render
