#include "mmvo/eval/association.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <tuple>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

// Indices of `v` ordered by value, so that a window of stamps is found by binary search even when
// a list is not sorted.
std::vector<int> SortedOrder(const std::vector<double>& v) {
  std::vector<int> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return v[x] < v[y]; });
  return order;
}

// Calls fn(j) for every j with |b[j] - t| <= max_diff_s.
template <class Fn>
void ForEachWithin(const std::vector<double>& b, const std::vector<int>& order, double t, double max_diff_s, Fn fn) {
  auto it = std::lower_bound(order.begin(), order.end(), t - max_diff_s, [&](int j, double x) { return b[j] < x; });
  for (; it != order.end() && b[*it] <= t + max_diff_s; ++it) {
    if (std::abs(b[*it] - t) <= max_diff_s) fn(*it);
  }
}

}  // namespace

std::vector<StampMatch> AssociateStamps(const std::vector<double>& a, const std::vector<double>& b, double max_diff_s) {
  if (!(max_diff_s >= 0.0)) {
    throw InvalidInput("association: max difference must be >= 0 s, got " + std::to_string(max_diff_s));
  }
  const std::vector<int> order = SortedOrder(b);
  std::vector<StampMatch> candidates;
  for (int i = 0; i < static_cast<int>(a.size()); ++i) {
    ForEachWithin(b, order, a[i], max_diff_s, [&](int j) { candidates.push_back({i, j, std::abs(a[i] - b[j])}); });
  }
  // Smallest difference first; ties broken by index so the result does not depend on sort order.
  std::sort(candidates.begin(), candidates.end(), [](const StampMatch& x, const StampMatch& y) {
    return std::tie(x.diff_s, x.a, x.b) < std::tie(y.diff_s, y.a, y.b);
  });
  std::vector<bool> used_a(a.size(), false), used_b(b.size(), false);
  std::vector<StampMatch> matches;
  for (const StampMatch& c : candidates) {
    if (used_a[c.a] || used_b[c.b]) continue;
    used_a[c.a] = used_b[c.b] = true;
    matches.push_back(c);
  }
  std::sort(matches.begin(), matches.end(), [](const StampMatch& x, const StampMatch& y) { return x.a < y.a; });
  return matches;
}

std::vector<double> TrajectoryStamps(const Trajectory& trajectory) {
  std::vector<double> stamps;
  stamps.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) stamps.push_back(p.timestamp_s);
  return stamps;
}

std::vector<bool> HasStampWithin(const std::vector<double>& query, const std::vector<double>& reference,
                                 double max_diff_s) {
  const std::vector<int> order = SortedOrder(reference);
  std::vector<bool> out(query.size(), false);
  for (size_t i = 0; i < query.size(); ++i) {
    ForEachWithin(reference, order, query[i], max_diff_s, [&](int) { out[i] = true; });
  }
  return out;
}

}  // namespace mmvo
