#include "features/orientation.h"

#include <cmath>
#include <opencv2/core/utility.hpp>
#include <string>

#include "mmvo/core/error.h"

namespace mmvo::internal {

void AssignIntensityCentroidAngles(const FrameImages& images, int radius_px, std::vector<cv::KeyPoint>* keypoints) {
  // Half width of the disc at each row offset.
  std::vector<int> half_width(radius_px + 1);
  for (int dy = 0; dy <= radius_px; ++dy) {
    half_width[dy] = static_cast<int>(std::lround(std::sqrt(double(radius_px * radius_px - dy * dy))));
  }
  for (const cv::KeyPoint& k : *keypoints) {
    if (k.angle < 0.f && (k.octave < 0 || k.octave >= images.NumLevels())) {
      throw InvalidInput("intensity centroid: keypoint octave " + std::to_string(k.octave) + " outside the pyramid");
    }
  }
  // Keypoints are independent: stripes of OpenCV's pool (serial inside a concurrent extraction).
  // The moments fit in int: a row's weighted sum is at most 255 r (r + 1), and r <= 50 (patch_size <= 101).
  cv::parallel_for_(cv::Range(0, static_cast<int>(keypoints->size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      cv::KeyPoint& k = (*keypoints)[i];
      if (k.angle >= 0.f) continue;
      const cv::Mat& level = images.Level(k.octave);
      const double scale = images.Scale(k.octave);
      const int cx = cvRound(k.pt.x / scale), cy = cvRound(k.pt.y / scale);
      int m10 = 0, m01 = 0;
      for (int dy = -radius_px; dy <= radius_px; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= level.rows) continue;
        const int w = half_width[std::abs(dy)];
        const int x0 = std::max(cx - w, 0), x1 = std::min(cx + w, level.cols - 1);
        const uint8_t* row = level.ptr<uint8_t>(y);
        int sum = 0, weighted = 0;
        for (int x = x0; x <= x1; ++x) {
          sum += row[x];
          weighted += (x - cx) * row[x];
        }
        m10 += weighted;
        m01 += dy * sum;
      }
      // fastAtan2 returns [0, 360) degrees; a flat patch (zero moments) gets 0.
      k.angle = cv::fastAtan2(static_cast<float>(m01), static_cast<float>(m10));
      if (k.angle >= 360.f) k.angle = 0.f;
    }
  });
}

}  // namespace mmvo::internal
