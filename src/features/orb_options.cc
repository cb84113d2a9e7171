#include "mmvo/features/orb_options.h"

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void OrbOptions::Visit(OptionVisitor& v) {
  v.Field("max_features", &max_features, "keypoints kept per frame", Range::AtLeast(1));
  v.Field("scale_factor", &scale_factor, "pyramid decimation ratio", Range{1.0, 2.0, true});
  v.Field("levels", &levels, "pyramid levels", Range::Closed(1, 16));
  v.Field("fast_threshold", &fast_threshold, "FAST threshold [grey levels]", Range::Closed(1, 254));
  v.Field("edge_threshold", &edge_threshold, "border without keypoints [px]", Range::Closed(0, 200));
  v.Field("patch_size", &patch_size, "rBRIEF / orientation patch side [px]", Range::Closed(5, 101));
  v.Field("score_type", &score_type, "keypoint ranking", {"harris", "fast"});
}

void OrbOptions::Validate() const {
  OrbOptions copy = *this;
  CheckRanges(VisitOf(&copy), "features.orb");
}

}  // namespace mmvo
