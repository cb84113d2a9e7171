#include "mmvo/tracking/tracker_options.h"

#include <algorithm>
#include <string>
#include <vector>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void DepthOptions::Visit(OptionVisitor& v) {
  v.Field("min_depth_m", &min_depth_m, "nearest usable depth [m]", Range::NonNegative());
  v.Field("max_depth_m", &max_depth_m, "farthest usable depth [m]", Range::Positive());
  v.Field("max_relative_spread", &max_relative_spread, "3x3 depth spread / depth limit", Range::Positive());
  v.Field("line_samples", &line_samples, "depth samples along a line segment", Range::Closed(2, 100));
  v.Field("line_min_samples", &line_min_samples, "samples with depth a 3D segment needs", Range::AtLeast(2));
  v.Field("line_edge_offset_px", &line_edge_offset_px, "side offset tried at depth edges [px]", Range::NonNegative());
  v.Field("line_max_offset_m", &line_max_offset_m, "sample distance from the 3D line, constant part [m]",
          Range::NonNegative());
  v.Field("line_max_offset_ratio", &line_max_offset_ratio, "sample distance from the 3D line per metre depth",
          Range::NonNegative());
}

void DepthOptions::Validate() const {
  DepthOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.depth");
  if (line_min_samples > line_samples) {
    throw ConfigError("tracker.depth.line_min_samples (" + std::to_string(line_min_samples) +
                      ") exceeds tracker.depth.line_samples (" + std::to_string(line_samples) + ")");
  }
  if (min_depth_m >= max_depth_m) throw ConfigError("tracker.depth: min_depth_m must be < max_depth_m");
}

void TrackingLossOptions::Visit(OptionVisitor& v) {
  v.Field("max_predicted_s", &max_predicted_s, "predicted-only time before loss of tracking [s]", Range::NonNegative());
  v.Field("min_keyframe_points", &min_keyframe_points, "depth-valid features to anchor a keyframe", Range::AtLeast(4));
  v.Field("retry_last_tracked", &retry_last_tracked, "retry a failed pose against the newest tracked frame");
}

void TrackingLossOptions::Validate() const {
  TrackingLossOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.loss");
}

void TrackerOptions::Visit(OptionVisitor& v) {
  v.Nested("features", &features);
  v.Nested("matcher", &matcher);
  v.Nested("line_matcher", &line_matcher);
  v.Nested("scoring", &scoring);
  v.Nested("pnp", &pnp);
  v.Nested("cme", &cme);
  v.Nested("keyframe", &keyframe);
  v.Nested("depth", &depth);
  v.Field("rolling_shutter", &rolling_shutter,
          "move each observation to the frame's timestamp with the motion prior (cameras with readout_ms > 0)");
  v.Nested("loss", &loss);
  v.Nested("map", &map);
  v.Nested("reloc", &reloc);
  v.Nested("imu", &imu);
  v.Field("budget_ms", &budget_ms,
          "time per frame for the dynamic feature composition [ms]; 0 off, -1 the frame period", Range::AtLeast(-1.0));
  v.Nested("budget", &budget);
}

void TrackerOptions::Validate() const {
  features.Validate();
  matcher.Validate();
  line_matcher.Validate();
  scoring.Validate();
  pnp.Validate();
  cme.Validate();
  keyframe.Validate();
  depth.Validate();
  loss.Validate();
  map.Validate();
  reloc.Validate();
  imu.Validate();
  budget.Validate();
  if (budget_ms < 0.0 && budget_ms != -1.0) {
    throw ConfigError("tracker.budget_ms: must be 0 (off), -1 (the frame period) or a time > 0 [ms], got " +
                      std::to_string(budget_ms));
  }
  for (const std::string& d : map.detectors) {
    if (std::find(features.detectors.begin(), features.detectors.end(), d) == features.detectors.end()) {
      throw ConfigError("tracker.map.detectors: '" + d + "' is not one of tracker.features.detectors");
    }
  }
}

}  // namespace mmvo
