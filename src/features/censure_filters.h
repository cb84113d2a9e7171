// The filter stage of CenSurE (censure_detector.cc): integral images and the bi-level
// centre-surround responses of every scale at every pixel. Internal to libmmvo.
//
// Shapes (Agrawal et al. 2008, Fig. 1) of scale n, with inner half size n and outer half size 2n
// (the paper's (2n+1) / (4n+1) boxes):
//   box:  the difference of boxes (DOB), |dx| <= h and |dy| <= h;
//   star: a box plus the same box turned by 45° (the diamond |dx| + |dy| <= round(h·√2)), summed
//         with weight 1 each: weight 2 on their octagonal intersection, 1 on the eight tips, so the
//         shape is symmetric under 45° rotations (the box alone is only under 90°), approximating
//         the paper's octagon filters at twice the cost of boxes.
// Response = mean(inner shape) - mean(outer shape minus inner shape) [grey levels], the weights
// being the pixel counts of the (weighted) shapes. The filter has zero DC and a blob of matching
// size and contrast c gives ~c at every scale, so responses compare across scales.
//
// Box sums come from the ordinary integral image. Diamond sums come from "cone" integrals: in the
// rotated coordinates u = x + y, v = x - y a diamond is an axis-aligned box, so its sum is four
// lookups into Q(u, v) = Σ_{u' <= u, v' <= v} I, i.e. the sum over the left-opening cone
// x' <= x - |y' - y|. Two of the four corners fall between pixels, so Q is kept on the pixel grid
// (cone_even, apex at (x, y)) and on the grid offset by (½, ½) (cone_odd). Both are built row by
// row from upper and lower half-cones, which satisfy U(x, y) = U(x-1, y-1) + rowsum(y, <= x).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace mmvo::internal {

struct CensureScale {
  int n = 0;               // scale index (inner half size)
  int inner_box = 0;       // half side of the inner box [px]
  int outer_box = 0;       // half side of the outer box [px]
  int inner_diamond = -1;  // |dx| + |dy| radius of the inner diamond [px], -1 = none (box shape)
  int outer_diamond = -1;  // same, outer
  float inner_weight = 0;  // 1 / weighted pixel count of the inner shape
  float ring_weight = 0;   // 1 / weighted pixel count of outer minus inner
  int margin = 0;          // lookups stay inside the image for pixels at least this far from the border
};

// Scales n = 1..num_scales of the given shape.
std::vector<CensureScale> MakeCensureScales(int num_scales, bool star);

class CensureIntegrals {
 public:
  void Compute(const cv::Mat& gray, bool star);  // gray: CV_8UC1

  // Sum over |dx| <= h, |dy| <= h around (x, y); the box must lie inside the image.
  int BoxSum(int x, int y, int h) const;
  // Sum over |dx| + |dy| <= b around (x, y); needs b + 1 <= y, y + b < rows, b <= x, x + b < cols.
  int DiamondSum(int x, int y, int b) const;

  cv::Mat box;        // (rows+1) x (cols+1) CV_32S, box(y, x) = Σ_{y' < y, x' < x} I
  cv::Mat cone_even;  // rows x (cols+1) CV_32S, (y, x+1) = Q at pixel (x, y); column 0 = x of -1
  cv::Mat cone_odd;   // rows x (cols+1) CV_32S, (y, x+1) = Q at (x + ½, y + ½)

 private:
  cv::Mat row_prefix_, lower_;  // scratch
};

// (*responses)[s] = CV_32F response of scales[s] at every pixel at least `margin` px from the
// border (margin >= every scale's margin), unset elsewhere. Rows in parallel (cv::parallel_for_).
void ComputeCensureResponses(const CensureIntegrals& integrals, const std::vector<CensureScale>& scales, int margin,
                             std::vector<cv::Mat>* responses);

struct CensureExtremum {
  int x = 0, y = 0;  // pixel
  int scale = 0;     // index into the scale list
  float value = 0;   // signed response: > 0 bright blob, < 0 dark blob
};

// Steps 1-2 of CenSurE in one streamed pass over the rows (parallel): pixels at least margin + 1 px
// from the border whose |response| >= threshold and which are strict maxima (or minima) of their
// 3 x 3 x 3 scale-space neighbourhood, at scales 1..size-2 of `scales`. Sorted by row, then scale,
// then column: deterministic whatever the threading.
std::vector<CensureExtremum> FindCensureExtrema(const CensureIntegrals& integrals,
                                                const std::vector<CensureScale>& scales, int margin, float threshold);

}  // namespace mmvo::internal
