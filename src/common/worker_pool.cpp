#include "torq/common/worker_pool.hpp"

#include <algorithm>

#include "torq/common/error.hpp"

namespace torq {

WorkerPool::WorkerPool(int threads) {
  if (threads < 1) throw InternalError("WorkerPool: at least one thread");
  errors_.resize(threads);
  workers_.reserve(threads - 1);
  for (int part = 1; part < threads; ++part) workers_.emplace_back([this, part] { work(part); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

int WorkerPool::hardware_threads() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void WorkerPool::run(const std::function<void(int)>& part) {
  std::fill(errors_.begin(), errors_.end(), nullptr);
  if (!workers_.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &part;
    running_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  try {
    part(0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  if (!workers_.empty()) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return running_ == 0; });
    task_ = nullptr;
  }
  for (const std::exception_ptr& error : errors_)
    if (error) std::rethrow_exception(error);
}

void WorkerPool::work(int part) {
  long seen = 0;
  for (;;) {
    const std::function<void(int)>* task = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      task = task_;
    }
    try {
      (*task)(part);
    } catch (...) {
      errors_[part] = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--running_ == 0) done_.notify_one();
    }
  }
}

}  // namespace torq
