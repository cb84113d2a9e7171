// oFAST (ORB's detector, Rublee et al. 2011) on the shared FrameImages pyramid: FAST-9 with
// non-maximum suppression on every level, a per-level budget that decreases geometrically with the
// level area (as cv::ORB distributes it), ranking by the Harris measure (or the FAST score).
// Orientation (intensity centroid) is left to FeatureExtractor, which computes it only for the
// keypoints that survive the grid selection.
//
// Written here rather than calling cv::ORB::detect because cv::ORB builds its own pyramid on every
// call; sharing one pyramid with the descriptor and the other detectors was the point.
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>

#include "features/factories.h"
#include "features/keypoint_utils.h"

namespace mmvo::internal {
namespace {

constexpr int kHarrisBlock = 7;    // side of the Harris window [level px] (ORB's)
constexpr double kHarrisK = 0.04;  // Harris sensitivity constant

// Harris measure det(M) - k tr(M)^2 of the Sobel second-moment matrix M over a 7x7 block centred
// on (x, y), normalised so that it does not depend on the block size or the 8-bit range. The block
// plus the Sobel ring must lie inside the image.
float HarrisMeasure(const cv::Mat& img, int x, int y) {
  const int r = kHarrisBlock / 2;
  double a = 0, b = 0, c = 0;
  for (int dy = -r; dy <= r; ++dy) {
    const uint8_t* up = img.ptr<uint8_t>(y + dy - 1);
    const uint8_t* mid = img.ptr<uint8_t>(y + dy);
    const uint8_t* dn = img.ptr<uint8_t>(y + dy + 1);
    for (int u = x - r; u <= x + r; ++u) {
      const int ix = (up[u + 1] + 2 * mid[u + 1] + dn[u + 1]) - (up[u - 1] + 2 * mid[u - 1] + dn[u - 1]);
      const int iy = (dn[u - 1] + 2 * dn[u] + dn[u + 1]) - (up[u - 1] + 2 * up[u] + up[u + 1]);
      a += ix * ix;
      b += iy * iy;
      c += ix * iy;
    }
  }
  const double norm = 1.0 / (4.0 * kHarrisBlock * 255.0);
  const double n4 = norm * norm * norm * norm;
  return static_cast<float>((a * b - c * c - kHarrisK * (a + b) * (a + b)) * n4);
}

// Keypoints per level: a geometric series in 1/scale_factor summing to `total` (ORB's rule, so
// that each level gets a share proportional to its side length).
std::vector<int> LevelBudgets(int total, double scale_factor, int levels) {
  std::vector<int> n(levels, 0);
  const double f = 1.0 / scale_factor;
  double per_level = total * (1.0 - f) / (1.0 - std::pow(f, levels));
  int sum = 0;
  for (int k = 0; k + 1 < levels; ++k) {
    n[k] = cvRound(per_level);
    sum += n[k];
    per_level *= f;
  }
  n[levels - 1] = std::max(total - sum, 0);
  return n;
}

// FAST-9 corners with non-maximum suppression at least `border` px inside `img`: the corners (and
// their order and scores) that FAST over the whole level gives there, without testing the pixels
// of the border. FAST tests a pixel only 3 px inside the image it is given, and the suppression
// compares a corner with its 8 neighbours' scores, so a region 4 px wider than the kept one on each
// side gives every kept pixel the neighbourhood it has in the whole level. Measured: FAST on every
// level of a 640x480 frame with edge_threshold 31, 3.6 -> 2.6 ms.
void DetectFastInside(const cv::Mat& img, int border, int threshold, std::vector<cv::KeyPoint>* found) {
  constexpr int kFastReach = 4;  // FAST's 3-px circle plus the suppression's neighbour
  const int pad = std::max(border - kFastReach, 0);
  found->clear();
  if (img.cols - 2 * pad <= 2 * kFastReach || img.rows - 2 * pad <= 2 * kFastReach) return;
  cv::FAST(img(cv::Rect(pad, pad, img.cols - 2 * pad, img.rows - 2 * pad)), *found, threshold, true);
  for (cv::KeyPoint& kp : *found) kp.pt += cv::Point2f(static_cast<float>(pad), static_cast<float>(pad));
  cv::KeyPointsFilter::runByImageBorder(*found, img.size(), border);
}

class OrbDetector final : public FeatureDetector {
 public:
  explicit OrbDetector(const OrbOptions& options) : o_(options) {}
  std::string Name() const override { return "orb"; }
  int MaxFeatures() const override { return o_.max_features; }

  void Detect(const FrameImages& images, int max_keypoints, std::vector<cv::KeyPoint>* keypoints) override {
    keypoints->clear();
    const int levels = std::min(o_.levels, images.NumLevels());
    const std::vector<int> budget = LevelBudgets(max_keypoints, images.scale_factor(), levels);
    std::vector<std::vector<cv::KeyPoint>> per_level(levels);
    // Levels are independent; inside a concurrent extraction OpenCV runs this loop serially.
    cv::parallel_for_(cv::Range(0, levels), [&](const cv::Range& range) {
      for (int k = range.start; k < range.end; ++k) DetectLevel(images, k, budget[k], &per_level[k]);
    });
    for (auto& level : per_level) keypoints->insert(keypoints->end(), level.begin(), level.end());
  }

 private:
  void DetectLevel(const FrameImages& images, int k, int budget, std::vector<cv::KeyPoint>* out) const {
    if (budget <= 0) return;
    const cv::Mat& img = images.Level(k);
    // The Harris window needs its radius plus the Sobel pixel inside the level.
    const int border = std::max(o_.edge_threshold, kHarrisBlock / 2 + 1);
    std::vector<cv::KeyPoint> found;
    DetectFastInside(img, border, o_.fast_threshold, &found);
    if (o_.score_type == "harris") {
      // FAST's score ranks corners poorly: keep twice the budget by it, then rank by Harris.
      KeepStrongest(2 * budget, &found);
      for (cv::KeyPoint& kp : found) kp.response = HarrisMeasure(img, cvRound(kp.pt.x), cvRound(kp.pt.y));
    }
    KeepStrongest(budget, &found);
    const float scale = static_cast<float>(images.Scale(k));
    for (cv::KeyPoint& kp : found) {
      kp.pt *= scale;
      kp.octave = k;
      kp.size = o_.patch_size * scale;
      kp.angle = -1.f;
    }
    *out = std::move(found);
  }

  OrbOptions o_;
};

}  // namespace

std::unique_ptr<FeatureDetector> CreateOrbDetector(const FeatureOptions& options) {
  return std::make_unique<OrbDetector>(options.orb);
}

}  // namespace mmvo::internal
