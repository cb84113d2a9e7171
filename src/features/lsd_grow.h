// The line-support-region core of LSD (von Gioi et al. 2012), written for speed: level-line
// regions grown from the strongest gradients, approximated by rectangles and validated a
// contrario, without LSD's iterative rectangle improvement (one NFA test per region instead of up
// to a few dozen). Used by the `grow` variant of the `lsd` detector on a half-resolution image,
// whose segments are then refined at full resolution (line_geometry.h). Internal to libmmvo.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "features/line_geometry.h"

namespace mmvo::internal {

struct GrowParams {
  double gradient_threshold = 5.2;    // minimum gradient magnitude [grey levels / px]; LSD's
                                      // q / sin(tau) with q = 2 and tau = 22.5 deg
  double angle_tolerance_deg = 22.5;  // level-line alignment tolerance tau
  double density_threshold = 0.7;     // region pixels / rectangle area
  double log_eps = 0.0;               // -log10(NFA) must exceed this
  int min_region_px = 8;              // smaller regions are not considered (pixels)
};

// One pixel of a growing region.
struct RegionPixel {
  int index;       // y * cols + x
  int16_t x, y;    // [px]
  int16_t ux, uy;  // unit gradient direction, scaled by kUnitScale
  float weight;    // gradient magnitude
};

// Scratch buffers of one detector instance, kept across calls to avoid reallocating them.
struct GrowScratch {
  // Per pixel: the unit gradient (x, y interleaved, scaled by kUnitScale) while the pixel is free
  // to join a region, (0, 0) once it is used or when its gradient is below the threshold; the
  // zero vector fails every alignment test, so one load answers both questions.
  std::vector<int16_t> direction;
  std::vector<uint16_t> bin;  // 1 + magnitude class of usable pixels, 0 otherwise
  float magnitude_base = 0;   // magnitude = magnitude_base + bin / kBinsPerUnit
  std::vector<int> order, histogram;
  std::vector<RegionPixel> region, kept;
};

constexpr float kUnitScale = 16384.f;
constexpr float kBinsPerUnit = 4.f;  // magnitude classes per grey level

// Detects segments in `gray` (CV_8UC1). Coordinates are those of `gray`; the segment directions
// follow the convention of line_geometry.h; width_px is the rectangle width.
void GrowSegments(const cv::Mat& gray, const GrowParams& params, GrowScratch* scratch, std::vector<Segment>* segments);

}  // namespace mmvo::internal
