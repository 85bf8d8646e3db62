// A persistent pool that runs fn(i) for i in [0, n) on the calling thread and
// `threads - 1` helpers, and returns when all are done. Helpers spin for a
// short while before they sleep: a world step is ~0.1 ms of work, and a
// condition-variable wake-up on this kind of VM costs about as much. Each index writes only
// its own output, so results do not depend on the number of threads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace wildfire {

class WorkerPool {
 public:
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // An exception thrown by fn(i) on any thread is rethrown here once every index has run
  // (the first one, if several threw).
  void Run(int n, const std::function<void(int)>& fn);
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

 private:
  void Work();
  void Helper();

  std::vector<std::thread> helpers_;
  std::mutex mu_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  std::atomic<int> next_{0};
  std::atomic<int> busy_{0};
  std::atomic<long> generation_{0};
  bool quit_ = false;
  std::mutex error_mu_;
  std::exception_ptr error_;
};

}  // namespace wildfire
