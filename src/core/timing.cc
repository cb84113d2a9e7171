#include "mmvo/core/timing.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mmvo {

double ThreadCpuMs() {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  timespec t{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) == 0) return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
#endif
  return 0.0;
}

double Percentile(std::vector<double> values, double percent) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(percent, 0.0, 100.0) / 100.0 * (values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (pos - lo);
}

TimingSummary StageTimings::Summary(const std::string& stage) const {
  TimingSummary s;
  const auto it = samples_.find(stage);
  if (it == samples_.end() || it->second.empty()) return s;
  const auto& v = it->second;
  s.count = static_cast<int>(v.size());
  s.mean_ms = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  s.p50_ms = Percentile(v, 50);
  s.p95_ms = Percentile(v, 95);
  s.max_ms = *std::max_element(v.begin(), v.end());
  return s;
}

double StageTimings::Min(const std::string& stage) const {
  const auto it = samples_.find(stage);
  if (it == samples_.end() || it->second.empty()) return 0.0;
  return *std::min_element(it->second.begin(), it->second.end());
}

std::vector<std::string> StageTimings::Stages() const {
  std::vector<std::string> out;
  for (const auto& kv : samples_) out.push_back(kv.first);
  return out;
}

}  // namespace mmvo
