#include "mmvo/features/line_options.h"

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void LsdOptions::Visit(OptionVisitor& v) {
  v.Field("variant", &variant, "segment detector implementation", {"grow", "half_res", "faithful"});
  v.Field("refine", &refine, "faithful: OpenCV LSD refinement", {"std", "none"});
  v.Field("scale", &scale, "faithful: LSD's internal image scale", Range{0.0, 1.0, true});
  v.Field("gradient_quant", &gradient_quant, "LSD's gradient quantisation bound q [grey levels]", Range::Positive());
  v.Field("angle_tolerance_deg", &angle_tolerance_deg, "level-line alignment tolerance [deg]", Range{0.0, 90.0, true});
  // OpenCV asserts density_th < 1.
  v.Field("density_threshold", &density_threshold, "region pixels / rectangle area", Range::Closed(0.0, 0.999));
  v.Field("log_eps", &log_eps, "detection threshold on -log10(NFA)", Range::Any());
  v.Field("refine_full_res", &refine_full_res, "half_res, grow: refine segments at full resolution");
  v.Field("min_length_px", &min_length_px, "shortest segment kept [px]", Range::NonNegative());
  v.Field("max_lines", &max_lines, "longest segments kept (0: all)", Range::NonNegative());
}

void LsdOptions::Validate() const {
  LsdOptions copy = *this;
  CheckRanges(VisitOf(&copy), "features.lsd");
}

void LbdOptions::Visit(OptionVisitor& v) {
  v.Field("variant", &variant, "descriptor implementation", {"bands", "opencv"});
  // The region is 9 bands high; 1..31 px per band keeps it within a 280 px tall window.
  v.Field("band_width_px", &band_width_px, "rows per band [px]", Range::Closed(1, 31));
  v.Field("samples_along", &samples_along, "bands: samples per row along the segment", Range::Closed(1, 4096));
}

void LbdOptions::Validate() const {
  LbdOptions copy = *this;
  CheckRanges(VisitOf(&copy), "features.lbd");
}

}  // namespace mmvo
