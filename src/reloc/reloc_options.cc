#include "mmvo/reloc/reloc_options.h"

#include "mmvo/core/error.h"
#include "mmvo/reloc/place_descriptor.h"

namespace mmvo {

void PlaceOptions::Visit(OptionVisitor& v) {
  v.Field("method", &method, "place descriptor", RegisteredPlaceDescriptors());
  v.Field("width", &width, "thumbnail width [px]", Range::Closed(4, 320));
  v.Field("height", &height, "thumbnail height [px]", Range::Closed(3, 240));
  v.Field("blur_sigma", &blur_sigma, "thumbnail blur [thumbnail px]", Range::Closed(0.0, 10.0));
}

void RelocOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled, "relocalise against the keyframe database instead of starting a new origin");
  v.Field("while_predicted", &while_predicted, "also relocalise frames whose pose is still predicted");
  v.Field("max_wait_s", &max_wait_s, "lost this long without relocalising: a new origin [s]", Range::NonNegative());
  v.Field("max_candidates", &max_candidates, "keyframes verified per attempt", Range::AtLeast(1));
  v.Field("min_similarity", &min_similarity, "place similarity a candidate needs", Range::Closed(-1.0, 1.0));
  v.Field("ratio", &ratio, "descriptor ratio test best/second best", Range{0.0, 1.0, true});
  v.Field("max_distance", &max_distance, "largest accepted Hamming distance [bits]", Range::NonNegative());
  v.Field("ransac_iterations", &ransac_iterations, "PnP-RANSAC hypotheses per candidate", Range::AtLeast(1));
  v.Field("max_reprojection_px", &max_reprojection_px, "PnP inlier threshold [px]", Range::Positive());
  v.Field("min_inliers", &min_inliers, "PnP inliers a candidate needs", Range::AtLeast(6));
  v.Field("min_inlier_ratio", &min_inlier_ratio, "PnP inliers as a share of the matches", Range::Fraction());
  v.Field("min_depth_agreement", &min_depth_agreement, "share of projected points whose depth agrees",
          Range::Fraction());
  v.Field("depth_tolerance_m", &depth_tolerance_m, "depth agreement at 1 m, scaled with depth [m]", Range::Positive());
  v.Field("seed", &seed, "RANSAC sampling seed");
  v.Field("max_memory_mb", &max_memory_mb, "the keyframe database's memory bound [MiB]", Range::Positive());
  v.Nested("place", &place);
}

void RelocOptions::Validate() const {
  RelocOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.reloc");
}

}  // namespace mmvo
