#include "rearrange/render/encode_queue.h"

#include <stdexcept>

namespace rearrange::render {

EncodeQueue::EncodeQueue(std::size_t capacity) : capacity_(capacity), worker_([this] { work(); }) {
  if (capacity_ == 0) throw std::invalid_argument("EncodeQueue: capacity must be at least 1");
}

EncodeQueue::~EncodeQueue() {
  // the jobs still waiting run first (as encoding in place would have written them); a failure
  // among them has no caller left to go to
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void EncodeQueue::rethrow() {
  if (!failure_) return;
  std::exception_ptr e = failure_;
  failure_ = nullptr;
  std::rethrow_exception(e);
}

void EncodeQueue::add(std::function<void()> job) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return jobs_.size() < capacity_ || failure_; });
  rethrow();
  jobs_.push_back(std::move(job));
  lock.unlock();
  changed_.notify_all();
}

void EncodeQueue::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return (jobs_.empty() && !busy_) || failure_; });
  rethrow();
}

void EncodeQueue::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stopping, nothing left
    std::function<void()> job = std::move(jobs_.front());
    jobs_.pop_front();
    busy_ = true;
    lock.unlock();
    std::exception_ptr failed;
    try {
      job();
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    if (failed && !failure_) {
      failure_ = failed;
      jobs_.clear();  // what follows a failed frame is not written
    }
    changed_.notify_all();
  }
}

}  // namespace rearrange::render
