// Small keypoint-list helpers shared by the point detectors. Internal to libmmvo.
#pragma once

#include <algorithm>
#include <numeric>
#include <opencv2/core.hpp>
#include <vector>

namespace mmvo::internal {

// Keeps the n keypoints of largest response, sorted by decreasing response; equal responses keep
// their input order, so the result is deterministic (cv::KeyPointsFilter::retainBest keeps every
// tie at the cut and does not sort). The same result as a stable sort by response cut at n, found
// by a selection on indices (the input index breaks ties) and a sort of the n kept: FAST gives
// thousands of corners a level, and sorting them all, moving 28-byte keypoints, showed in profiles.
inline void KeepStrongest(int n, std::vector<cv::KeyPoint>* keypoints) {
  std::vector<cv::KeyPoint>& kps = *keypoints;
  const int total = static_cast<int>(kps.size());
  const int keep = std::clamp(n, 0, total);
  std::vector<int> order(total);
  std::iota(order.begin(), order.end(), 0);
  const auto stronger = [&kps](int a, int b) {
    if (kps[a].response != kps[b].response) return kps[a].response > kps[b].response;
    return a < b;
  };
  if (keep < total) std::nth_element(order.begin(), order.begin() + keep, order.end(), stronger);
  std::sort(order.begin(), order.begin() + keep, stronger);
  std::vector<cv::KeyPoint> kept;
  kept.reserve(keep);
  for (int i = 0; i < keep; ++i) kept.push_back(kps[order[i]]);
  kps.swap(kept);
}

}  // namespace mmvo::internal
