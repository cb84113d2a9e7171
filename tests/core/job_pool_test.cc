// The threads of the concurrent extraction jobs (core/job_pool.h).
#include "core/job_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace mmvo::internal {
namespace {

using std::chrono::milliseconds;

// Counts the stripes of one call that run at the same time: each stripe waits (up to `patience`)
// until `want` stripes have started, so the count is deterministic whenever the stripes can meet.
class Meeting {
 public:
  explicit Meeting(int want, milliseconds patience) : want_(want), patience_(patience) {}
  // True when `want` stripes were running together.
  bool Arrive() {
    std::unique_lock<std::mutex> lock(mu_);
    ++arrived_;
    cv_.notify_all();
    return cv_.wait_for(lock, patience_, [&] { return arrived_ >= want_; });
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  int arrived_ = 0;
  int want_;
  milliseconds patience_;
};

TEST(JobPool, EveryIndexRunsExactlyOnceInEveryRun) {
  JobPool pool(2);
  EXPECT_EQ(pool.Threads(), 2);
  for (int round = 0; round < 300; ++round) {
    const size_t n = 1 + round % 9;
    std::vector<std::atomic<int>> calls(n);
    pool.Run(n, [&](size_t k) { ++calls[k]; });
    for (size_t k = 0; k < n; ++k) ASSERT_EQ(calls[k].load(), 1) << "round " << round << ", index " << k;
  }
  pool.Run(0, [](size_t) { FAIL() << "no index to run"; });
}

TEST(JobPool, TheHelperRunsJobsBesideTheCaller) {
  JobPool pool(2);
  for (int round = 0; round < 5; ++round) {
    // Both jobs wait for each other: they finish only if two threads run them at once (a pool
    // that ran them one after the other would see each wait time out).
    Meeting meeting(2, milliseconds(10000));
    std::atomic<int> met{0};
    std::vector<std::thread::id> ran(2);
    pool.Run(2, [&](size_t k) {
      ran[k] = std::this_thread::get_id();
      met += meeting.Arrive() ? 1 : 0;
    });
    EXPECT_EQ(met.load(), 2) << "round " << round;
    EXPECT_NE(ran[0], ran[1]);
  }
}

TEST(JobPool, OneThreadRunsEverythingOnTheCaller) {
  JobPool pool(1);
  EXPECT_EQ(pool.Threads(), 1);
  EXPECT_EQ(JobPool(0).Threads(), 1);
  const auto caller = std::this_thread::get_id();
  std::vector<size_t> order;
  pool.Run(4, [&](size_t k) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(k);
  });
  EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3}));
}

TEST(JobPool, RethrowsTheLowestFailingIndexAfterEveryJobRan) {
  JobPool pool(2);
  std::atomic<int> ran{0};
  try {
    pool.Run(6, [&](size_t k) {
      ++ran;
      if (k == 4 || k == 2) throw std::runtime_error("job " + std::to_string(k));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "job 2");
  }
  EXPECT_EQ(ran.load(), 6);
  // The pool stays usable.
  std::atomic<int> again{0};
  pool.Run(3, [&](size_t) { ++again; });
  EXPECT_EQ(again.load(), 3);
}

// Two stripes of a cv::parallel_for_ that wait for each other: true when they ran together.
bool OpenCvStripesMeet(milliseconds patience) {
  Meeting meeting(2, patience);
  std::atomic<int> met{0};
  cv::parallel_for_(
      cv::Range(0, 2),
      [&](const cv::Range& r) {
        for (int i = r.start; i < r.end; ++i) met += meeting.Arrive() ? 1 : 0;
      },
      2);
  return met.load() == 2;
}

TEST(JobPool, OpenCvLoopsRunSeriallyWhileItRuns) {
  if (cv::getNumThreads() < 2 || !OpenCvStripesMeet(milliseconds(10000))) {
    GTEST_SKIP() << "OpenCV runs its loops on one thread here";
  }
  // Inside a job (and anywhere else in the process meanwhile), the same loop runs on one thread:
  // its stripes never meet, so the jobs cannot oversubscribe the cores.
  JobPool pool(2);
  std::atomic<int> met{0};
  pool.Run(2, [&](size_t) { met += OpenCvStripesMeet(milliseconds(300)) ? 1 : 0; });
  EXPECT_EQ(met.load(), 0);
  EXPECT_TRUE(OpenCvStripesMeet(milliseconds(10000)));  // and in parallel again afterwards
}

}  // namespace
}  // namespace mmvo::internal
