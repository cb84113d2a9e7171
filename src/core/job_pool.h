// Threads for the concurrent jobs of one frame: FeatureExtractor's detector chains (parallel mode) and
// the tracker's per-set matching. Internal to libmmvo.
//
// Why not OpenCV's pool: its TBB workers, once idle for a frame period, join a new parallel loop
// 3-4 ms late (measured on this project's 2-core machine: median 2.9-3.3 ms after 30 ms idle,
// against 0.06 ms for a condition variable), so in live replay, where frames arrive 33 ms apart,
// about one frame in three was extracted on one thread. These helpers sleep on a condition
// variable and wake within tens of microseconds.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mmvo::internal {

class JobPool {
 public:
  // `threads` threads in all: the caller of Run and threads - 1 helpers (none when threads <= 1).
  explicit JobPool(int threads);
  ~JobPool();
  JobPool(const JobPool&) = delete;
  JobPool& operator=(const JobPool&) = delete;

  int Threads() const { return static_cast<int>(helpers_.size()) + 1; }
  // The threads for `jobs` concurrent jobs: one per core, at most one per job, at least one.
  static int ThreadsFor(int jobs) {
    const int cores = static_cast<int>(std::thread::hardware_concurrency());  // 0 when unknown
    return std::max(1, std::min(jobs, cores));
  }

  // Runs fn(k) once for every k in [0, n): the caller and each helper that wakes in time take the
  // next index until none is left. Returns when every call has returned; then rethrows the
  // exception of the lowest index that threw (after all the others ran). One Run at a time.
  // While it runs, cv::parallel_for_ loops anywhere in the process (inside fn too) run serially:
  // Run is itself inside a one-stripe cv::parallel_for_, which marks OpenCV's nested region
  // (OpenCV parallelises only the outermost parallel_for_), so fn never oversubscribes the cores.
  void Run(size_t n, const std::function<void(size_t)>& fn);

 private:
  void Help();
  // Takes indices of the current job until none is left.
  void Work();

  std::mutex mu_;
  std::condition_variable wake_;  // helpers: a new job or stop
  std::condition_variable idle_;  // caller: the last helper left the job
  unsigned long generation_ = 0;  // counts jobs; a helper joins each at most once
  bool open_ = false;             // helpers may still join the current job
  int busy_ = 0;                  // helpers inside the current job
  bool stop_ = false;
  const std::function<void(size_t)>* fn_ = nullptr;
  size_t n_ = 0;
  std::atomic<size_t> next_{0};
  std::vector<std::exception_ptr> errors_;  // per index of the current job
  std::vector<std::thread> helpers_;        // last: they start once the rest exists
};

}  // namespace mmvo::internal
