#include "features/job_schedule.h"

#include <algorithm>
#include <numeric>

namespace mmvo::internal {

double Makespan(const std::vector<size_t>& order, const std::vector<double>& ms, const std::vector<char>& is_point,
                double tail_ms, int workers) {
  struct Worker {
    double t = 0.0;
    int job = -1;
    bool done = false;
  };
  std::vector<Worker> w(static_cast<size_t>(std::max(1, workers)));
  int points_left = static_cast<int>(std::count(is_point.begin(), is_point.end(), 1));
  size_t next = 0;
  double makespan = 0.0;
  for (;;) {
    Worker* cur = nullptr;
    for (Worker& x : w) {
      if (!x.done && (!cur || x.t < cur->t)) cur = &x;
    }
    if (!cur) break;
    const int finished = cur->job;
    cur->job = -1;
    if (finished >= 0 && is_point[finished] && --points_left == 0) {
      cur->t += tail_ms;
      continue;
    }
    if (next < order.size()) {
      cur->job = static_cast<int>(order[next++]);
      cur->t += ms[cur->job];
    } else {
      cur->done = true;
      makespan = std::max(makespan, cur->t);
    }
  }
  return makespan;
}

std::vector<size_t> ShortestOrder(const std::vector<double>& ms, const std::vector<char>& is_point, double tail_ms,
                                  int workers) {
  std::vector<size_t> order(ms.size());
  std::iota(order.begin(), order.end(), size_t{0});
  if (order.size() > 6) {
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ms[a] > ms[b]; });
    return order;
  }
  std::vector<size_t> best = order;
  double best_ms = Makespan(order, ms, is_point, tail_ms, workers);
  while (std::next_permutation(order.begin(), order.end())) {
    const double m = Makespan(order, ms, is_point, tail_ms, workers);
    if (m < best_ms) {
      best_ms = m;
      best = order;
    }
  }
  return best;
}

}  // namespace mmvo::internal
