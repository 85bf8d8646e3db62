#include "sim/worker_pool.h"

#include <chrono>
#include <exception>

namespace wildfire {

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < threads; ++i) helpers_.emplace_back([this] { Helper(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    quit_ = true;
  }
  start_.notify_all();
  for (auto& t : helpers_) t.join();
}

void WorkerPool::Work() {
  for (int i = next_.fetch_add(1); i < n_; i = next_.fetch_add(1)) {
    try {
      (*fn_)(i);
    } catch (...) {  // Run rethrows it on the caller's thread, once every index is done
      std::lock_guard<std::mutex> lock(error_mu_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

namespace {
// Spins until pred() or about 1 ms has passed; returns pred().
template <class Pred>
bool SpinFor(Pred pred) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::yield();
  }
  return true;
}
}  // namespace

void WorkerPool::Helper() {
  long seen = 0;
  for (;;) {
    if (!SpinFor([&] { return generation_.load() != seen; })) {
      std::unique_lock<std::mutex> lock(mu_);
      start_.wait(lock, [&] { return quit_ || generation_.load() != seen; });
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (quit_) return;
      seen = generation_.load();
    }
    Work();
    if (busy_.fetch_sub(1) == 1) {
      std::lock_guard<std::mutex> lock(mu_);
      done_.notify_one();
    }
  }
}

void WorkerPool::Run(int n, const std::function<void(int)>& fn) {
  if (helpers_.empty() || n < 2) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    fn_ = &fn;
    n_ = n;
    next_ = 0;
    busy_ = static_cast<int>(helpers_.size());
    ++generation_;
  }
  start_.notify_all();
  Work();
  if (!SpinFor([&] { return busy_.load() == 0; })) {
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [&] { return busy_.load() == 0; });
  }
  std::exception_ptr error;
  {
    std::lock_guard<std::mutex> lock(error_mu_);
    error.swap(error_);
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace wildfire
