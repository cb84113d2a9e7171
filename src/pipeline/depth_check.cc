#include "pipeline/depth_check.h"

#include <cstdint>

#include "mmvo/core/text_output.h"

namespace mmvo {

void DepthCheck::Add(const RgbdFrame& frame) {
  ++seen_;
  if (frame.depth_raw.empty() || frame.depth_raw.type() != CV_16UC1) return;
  ++frames_;
  depth_scale_ = frame.depth_scale;
  const double scale = frame.depth_scale > 0.0 ? frame.depth_scale : 1.0;
  long valid = 0, sampled = 0;
  for (int v = 0; v < frame.depth_raw.rows; v += 4) {
    const uint16_t* row = frame.depth_raw.ptr<uint16_t>(v);
    for (int u = 0; u < frame.depth_raw.cols; u += 4) {
      ++sampled;
      const uint16_t raw = row[u];
      const double d = raw / scale;
      if (raw == 0) {
        ++zero_;
      } else if (raw == UINT16_MAX) {
        ++saturated_;
      } else if (d < kMinDepth_m) {
        ++near_;
      } else if (d > kMaxDepth_m) {
        ++far_;
      } else {
        ++valid;
      }
    }
  }
  valid_ += valid;
  if (sampled > 0 && valid >= kMinValidFraction * sampled) ++valid_frames_;
}

std::string DepthCheck::Problem() const {
  if (seen_ == 0 || valid_frames_ > 0) return "";
  if (frames_ == 0) {
    return "none of the " + std::to_string(seen_) +
           " frames has a depth image (no colour image found a depth partner; dataset.max_association_diff_s?)";
  }
  const long total = zero_ + saturated_ + near_ + far_ + valid_;
  const auto share = [&](long n) { return total > 0 ? 100.0 * n / total : 0.0; };
  std::string why;
  if (zero_ + saturated_ >= near_ + far_) {
    why = StrPrintf(
        "%.0f%% of the pixels are 0 (no measurement; a 32FC1 image of NaN converts to 0) and %.0f%% "
        "saturated (65535)",
        share(zero_), share(saturated_));
  } else {
    why = StrPrintf(
        "at depth_scale %g raw units per metre, %.0f%% of the measured pixels are nearer than %.1f m and "
        "%.0f%% farther than %.0f m: the camera's depth_scale is likely wrong (TUM 5000, RealSense 1000)",
        depth_scale_, share(near_), kMinDepth_m, share(far_), kMaxDepth_m);
  }
  return "no frame has usable depth (" + std::to_string(frames_) + " depth images): " + why;
}

}  // namespace mmvo
