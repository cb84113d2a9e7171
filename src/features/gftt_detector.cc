// Shi–Tomasi "good features to track" (Shi, Tomasi 1994; SPEC §3): response R = min(λ1, λ2) of the
// gradient second-moment matrix over a block_size window (Eq. 4.1, cv::cornerMinEigenVal), local
// maxima of R above quality_level x the frame's best, thinned greedily (strongest first) to
// min_distance_px. This is what cv::goodFeaturesToTrack does; it is written out because that call
// measured 26 ms instead of 3 ms on the warped test view (same number of maxima; the time is
// spent after the eigenvalue image) and cv::GFTTDetector wraps the same call.
#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "features/corner_response.h"
#include "features/factories.h"
#include "mmvo/core/options.h"

namespace mmvo {

void GfttOptions::Visit(OptionVisitor& v) {
  v.Field("max_features", &max_features, "keypoints kept per frame", Range::AtLeast(1));
  v.Field("quality_level", &quality_level, "min response / best response", Range{0.0, 1.0, true});
  v.Field("min_distance_px", &min_distance_px, "min distance between keypoints [px]", Range::NonNegative());
  v.Field("block_size", &block_size, "second-moment window side [px]", Range::Closed(2, 31));
  v.Field("use_harris", &use_harris, "rank by the Harris measure instead of min eigenvalue");
  v.Field("harris_k", &harris_k, "Harris sensitivity", Range::Closed(0.0, 0.25));
  v.Field("size_px", &size_px, "keypoint size until FEF2 estimates it [px]", Range::Positive());
}

void GfttOptions::Validate() const {
  GfttOptions copy = *this;
  CheckRanges(VisitOf(&copy), "features.gftt");
}

namespace internal {
namespace {

class GfttDetector final : public FeatureDetector {
 public:
  GfttDetector(const GfttOptions& options, int border_px) : o_(options), border_px_(border_px) {}
  std::string Name() const override { return "gftt"; }
  int MaxFeatures() const override { return o_.max_features; }

  void Detect(const FrameImages& images, int max_keypoints, std::vector<cv::KeyPoint>* keypoints) override {
    keypoints->clear();
    const cv::Mat& gray = images.gray();
    // Keypoints the descriptor would drop (too close to the border) must not take budget; the
    // 3 x 3 maximum test needs one more pixel.
    const int border = std::max(border_px_, 1);
    if (max_keypoints <= 0 || gray.cols <= 2 * border || gray.rows <= 2 * border) return;
    constexpr int kGradientSize = 3;
    if (o_.use_harris) {
      cv::cornerHarris(gray, response_, o_.block_size, kGradientSize, o_.harris_k);
    } else if (o_.block_size == 3) {
      MinEigenResponse3x3(gray, &response_);
    } else {
      cv::cornerMinEigenVal(gray, response_, o_.block_size, kGradientSize);
    }
    const cv::Rect inside(border, border, gray.cols - 2 * border, gray.rows - 2 * border);
    double best = 0.0;
    cv::minMaxLoc(response_(inside), nullptr, &best);
    if (!(best > 0.0)) return;
    const float threshold = static_cast<float>(o_.quality_level * best);
    std::vector<Corner> corners = LocalMaxima(inside, threshold);
    std::stable_sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) { return a.r > b.r; });
    ThinByDistance(corners, gray.size(), max_keypoints, keypoints);
  }

 private:
  struct Corner {
    float r;
    int x, y;
  };

  // Pixels >= threshold that are maxima of their 3 x 3 neighbourhood (ties: the first in raster
  // order wins), in raster order.
  std::vector<Corner> LocalMaxima(const cv::Rect& inside, float threshold) const {
    std::vector<Corner> out;
    const int x_end = inside.x + inside.width;
    for (int y = inside.y; y < inside.y + inside.height; ++y) {
      const float* up = response_.ptr<float>(y - 1);
      const float* mid = response_.ptr<float>(y);
      const float* down = response_.ptr<float>(y + 1);
      const auto is_maximum = [&](int x) {
        const float v = mid[x];
        return v >= threshold && v > up[x - 1] && v > up[x] && v > up[x + 1] && v > mid[x - 1] && v >= mid[x + 1] &&
               v >= down[x - 1] && v >= down[x] && v >= down[x + 1];
      };
      int x = inside.x;
#if CV_SIMD
      // The same test on a vector of pixels; most fail the threshold, and a vector with no maximum
      // costs one branch. The maxima of a vector are appended in raster order.
      const int lanes = cv::v_float32::nlanes;
      const cv::v_float32 vthreshold = cv::vx_setall_f32(threshold);
      for (; x + lanes <= x_end; x += lanes) {
        const cv::v_float32 v = cv::vx_load(mid + x);
        const cv::v_float32 is_max = (v >= vthreshold) & (v > cv::vx_load(up + x - 1)) & (v > cv::vx_load(up + x)) &
                                     (v > cv::vx_load(up + x + 1)) & (v > cv::vx_load(mid + x - 1)) &
                                     (v >= cv::vx_load(mid + x + 1)) & (v >= cv::vx_load(down + x - 1)) &
                                     (v >= cv::vx_load(down + x)) & (v >= cv::vx_load(down + x + 1));
        if (!cv::v_check_any(is_max)) continue;
        for (int k = 0; k < lanes; ++k) {
          if (is_maximum(x + k)) out.push_back({mid[x + k], x + k, y});
        }
      }
#endif
      for (; x < x_end; ++x) {
        if (is_maximum(x)) out.push_back({mid[x], x, y});
      }
    }
    return out;
  }

  // Greedy: accept corners strongest first unless one already accepted lies closer than
  // min_distance_px; accepted corners are binned in cells of that size, so only 3 x 3 cells are
  // searched.
  void ThinByDistance(const std::vector<Corner>& corners, const cv::Size& size, int max_keypoints,
                      std::vector<cv::KeyPoint>* keypoints) const {
    const double d = o_.min_distance_px;
    const int cell = std::max(1, static_cast<int>(std::ceil(d)));
    const int gw = (size.width + cell - 1) / cell, gh = (size.height + cell - 1) / cell;
    std::vector<std::vector<cv::Point2f>> grid(d > 0 ? gw * gh : 0);
    for (const Corner& c : corners) {
      if (static_cast<int>(keypoints->size()) >= max_keypoints) break;
      const cv::Point2f p(static_cast<float>(c.x), static_cast<float>(c.y));
      if (d > 0) {
        const int gx = c.x / cell, gy = c.y / cell;
        bool near = false;
        for (int y = std::max(gy - 1, 0); y <= std::min(gy + 1, gh - 1) && !near; ++y) {
          for (int x = std::max(gx - 1, 0); x <= std::min(gx + 1, gw - 1) && !near; ++x) {
            for (const cv::Point2f& q : grid[y * gw + x]) {
              const cv::Point2f e = p - q;
              if (e.dot(e) < d * d) {
                near = true;
                break;
              }
            }
          }
        }
        if (near) continue;
        grid[gy * gw + gx].push_back(p);
      }
      // octave 0: single scale; angle -1: the extractor assigns the intensity-centroid angle.
      keypoints->emplace_back(p, static_cast<float>(o_.size_px), -1.f, c.r, 0);
    }
  }

  GfttOptions o_;
  int border_px_;
  cv::Mat response_;  // scratch: R at every pixel
};

}  // namespace

std::unique_ptr<FeatureDetector> CreateGfttDetector(const FeatureOptions& options) {
  return std::make_unique<GfttDetector>(options.gftt, options.orb.edge_threshold);
}

}  // namespace internal
}  // namespace mmvo
