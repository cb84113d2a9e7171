#include "core/job_pool.h"

#include <opencv2/core/utility.hpp>

namespace mmvo::internal {

JobPool::JobPool(int threads) {
  for (int i = 1; i < threads; ++i) helpers_.emplace_back([this] { Help(); });
}

JobPool::~JobPool() {
  {
    const std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void JobPool::Work() {
  for (size_t k = next_++; k < n_; k = next_++) {
    try {
      (*fn_)(k);
    } catch (...) {
      errors_[k] = std::current_exception();  // each index is written by the one thread that took it
    }
  }
}

void JobPool::Help() {
  unsigned long seen = 0;
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    if (!open_) continue;  // woke after the caller had finished that job alone
    ++busy_;
    lock.unlock();
    Work();
    lock.lock();
    if (--busy_ == 0) idle_.notify_one();
  }
}

void JobPool::Run(size_t n, const std::function<void(size_t)>& fn) {
  if (n == 0) return;
  {
    const std::lock_guard<std::mutex> lock(mu_);
    fn_ = &fn;
    n_ = n;
    next_ = 0;
    errors_.assign(n, nullptr);
    open_ = !helpers_.empty();
    ++generation_;
  }
  wake_.notify_all();
  cv::parallel_for_(cv::Range(0, 1), [this](const cv::Range&) { Work(); });
  {
    // No helper joins from here on; wait for those that did.
    std::unique_lock<std::mutex> lock(mu_);
    open_ = false;
    idle_.wait(lock, [&] { return busy_ == 0; });
    fn_ = nullptr;
  }
  for (const std::exception_ptr& e : errors_) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace mmvo::internal
