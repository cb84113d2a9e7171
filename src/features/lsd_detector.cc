// The `lsd` line detector and its variants (mmvo/features/line_options.h).
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "features/factories.h"
#include "features/line_geometry.h"
#include "features/lsd_grow.h"
#include "mmvo/core/error.h"
#include "mmvo/core/pose.h"

namespace mmvo::internal {
namespace {

// Region widths of the half-resolution variants, converted to full-resolution pixels, are larger
// than what `faithful` reports for the same edge because the half-resolution image is blurred
// more; on the edge scene, the textured image and a TUM frame the median ratio
// faithful / (2 x half-resolution width) was 0.78-0.87 for `grow` and 0.69-0.82 for OpenCV at
// scale 0.5. One factor keeps FEF²'s cluster regions (5 x width) comparable across variants.
constexpr float kHalfResWidthScale = 0.8f;

class LsdDetector final : public LineDetector {
 public:
  explicit LsdDetector(const LsdOptions& o) : options_(o) {
    o.Validate();
    const double tau_deg = o.angle_tolerance_deg;
    if (o.variant != "grow") {
      const bool faithful = o.variant == "faithful";
      const int refine = faithful && o.refine == "none" ? cv::LSD_REFINE_NONE : cv::LSD_REFINE_STD;
      constexpr double kSigmaScale = 0.6;  // OpenCV's default Gaussian sigma / scale
      constexpr int kBins = 1024;          // OpenCV's default pseudo-ordering bins
      cv_lsd_ = cv::createLineSegmentDetector(refine, faithful ? o.scale : 0.5, kSigmaScale, o.gradient_quant, tau_deg,
                                              o.log_eps, o.density_threshold, kBins);
    }
    grow_.gradient_threshold = o.gradient_quant / std::sin(DegToRad(tau_deg));
    grow_.angle_tolerance_deg = tau_deg;
    grow_.density_threshold = o.density_threshold;
    grow_.log_eps = o.log_eps;
  }

  std::string Name() const override { return "lsd"; }

  void Detect(const cv::Mat& gray, LineFeatures* lines) override {
    if (gray.empty() || gray.type() != CV_8UC1) {
      throw InvalidInput("lsd: expected a non-empty CV_8UC1 image, got type " + cv::typeToString(gray.type()));
    }
    segments_.clear();
    const bool half_res = options_.variant != "faithful";
    if (options_.variant == "grow") {
      cv::pyrDown(gray, small_);
      GrowSegments(small_, grow_, &scratch_, &segments_);
      // pyrDown's pixel i is centred on full-resolution coordinate 2 i.
      for (Segment& s : segments_) {
        s.p0 *= 2.f;
        s.p1 *= 2.f;
        s.width_px *= 2.f;
      }
    } else {
      cv_lsd_->detect(gray, cv_lines_, cv_widths_);
      for (size_t i = 0; i < cv_lines_.size(); ++i) {
        const cv::Vec4f& l = cv_lines_[i];
        segments_.push_back({{l[0], l[1]}, {l[2], l[3]}, static_cast<float>(cv_widths_[i])});
      }
    }
    if (half_res) {
      for (Segment& s : segments_) s.width_px *= kHalfResWidthScale;
    }
    // Select first: refining costs per segment and barely changes lengths.
    SelectSegments(static_cast<float>(options_.min_length_px), options_.max_lines, &segments_);
    if (half_res && options_.refine_full_res) {
      RefineSegments(gray, RefineParams{}, &segments_);
      SelectSegments(0.f, 0, &segments_);  // refinement changes lengths slightly: re-sort only
    }
    lines->keylines.clear();
    lines->widths_px.clear();
    lines->keylines.reserve(segments_.size());
    lines->widths_px.reserve(segments_.size());
    for (const Segment& s : segments_) {
      lines->keylines.push_back(MakeKeyLine(s, static_cast<int>(lines->keylines.size()), gray.size()));
      lines->widths_px.push_back(std::max(1.f, s.width_px));
    }
  }

 private:
  LsdOptions options_;
  cv::Ptr<cv::LineSegmentDetector> cv_lsd_;
  GrowParams grow_;
  // Scratch kept across frames.
  GrowScratch scratch_;
  cv::Mat small_;
  std::vector<Segment> segments_;
  std::vector<cv::Vec4f> cv_lines_;
  std::vector<double> cv_widths_;
};

}  // namespace

std::unique_ptr<LineDetector> CreateLsdDetector(const FeatureOptions& options) {
  return std::make_unique<LsdDetector>(options.lsd);
}

}  // namespace mmvo::internal
