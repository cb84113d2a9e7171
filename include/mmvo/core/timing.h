// Per-stage wall-clock timing: a stopwatch and an accumulator of per-frame durations.
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace mmvo {

// The calling thread's CPU time so far [ms] (POSIX CLOCK_THREAD_CPUTIME_ID; 0 where there is none).
double ThreadCpuMs();

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double ElapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }
  void Restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Summary of one stage's durations over a run.
struct TimingSummary {
  int count = 0;
  double mean_ms = 0.0, p50_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;
};

// Collects stage name -> per-frame durations (milliseconds).
class StageTimings {
 public:
  void Add(const std::string& stage, double ms) { samples_[stage].push_back(ms); }
  TimingSummary Summary(const std::string& stage) const;
  double Min(const std::string& stage) const;  // 0 for a stage without samples
  std::vector<std::string> Stages() const;
  bool Empty() const { return samples_.empty(); }

 private:
  std::map<std::string, std::vector<double>> samples_;
};

// Percentile (0..100) of a sample by linear interpolation; 0 for an empty sample.
double Percentile(std::vector<double> values, double percent);

}  // namespace mmvo
