#pragma once
// A fixed set of threads that run one task at a time, each thread its own part of it, for
// evaluations split over the knots. The calling thread takes part 0, so a pool of one thread
// starts none and runs the task inline. Threads are started once and wait between tasks:
// an interior-point iteration evaluates a few times, and starting threads per evaluation
// would cost as much as a small transcription's evaluation.
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace torq {

class WorkerPool {
 public:
  /// `threads` >= 1 parts per task (threads - 1 started here).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs part(0), ..., part(size() - 1) at once, part 0 on the calling thread, and returns
  /// when all have returned. If parts throw, the exception of the lowest-numbered one is
  /// rethrown here once all have finished. Not reentrant: one task at a time.
  void run(const std::function<void(int part)>& part);

  /// The number of hardware threads, at least 1.
  static int hardware_threads();

 private:
  void work(int part);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* task_ = nullptr;
  long generation_ = 0;  // counts tasks, so that a worker runs each once
  int running_ = 0;      // workers still in the current task
  bool stopping_ = false;
  std::vector<std::exception_ptr> errors_;  // per part
};

}  // namespace torq
