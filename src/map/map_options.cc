#include "mmvo/map/map_options.h"

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void MapSearchOptions::Visit(OptionVisitor& v) {
  v.Field("radius_px", &radius_px, "search radius at pyramid level 0 [px]", Range::Positive());
  v.Field("pose_sigmas", &pose_sigmas, "radius widening per projected pose standard deviation", Range::NonNegative());
  v.Field("max_radius_px", &max_radius_px, "largest search radius [px]", Range::Positive());
  v.Field("max_descriptor_distance", &max_descriptor_distance, "largest Hamming distance of a match [bits]",
          Range::Closed(0, 256));
  v.Field("ratio", &ratio, "best / second-best descriptor distance limit", Range::Closed(0.0, 1.0));
  v.Field("level_window", &level_window, "pyramid levels around the predicted one", Range::Closed(0, 16));
  v.Field("max_view_angle_deg", &max_view_angle_deg, "largest angle to the mean viewing direction [deg]",
          Range::Closed(0.0, 180.0));
  v.Field("fuse_max_descriptor_distance", &fuse_max_descriptor_distance,
          "largest Hamming distance when fusing duplicates [bits]", Range::Closed(0, 256));
}

void MapBaOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled, "refine the window by bundle adjustment on each new keyframe");
  v.Field("window_keyframes", &window_keyframes, "newest keyframes optimised", Range::Closed(2, 100));
  v.Field("first_pass_iterations", &first_pass_iterations, "LM iterations before outlier removal",
          Range::Closed(1, 1000));
  v.Field("second_pass_iterations", &second_pass_iterations, "LM iterations after outlier removal (0: none)",
          Range::Closed(0, 1000));
  v.Field("chi2_reprojection", &chi2_reprojection, "outlier chi² of a reprojection [sigma²]", Range::Positive());
  v.Field("chi2_reprojection_depth", &chi2_reprojection_depth, "outlier chi² of reprojection + depth [sigma²]",
          Range::Positive());
  v.Field("depth_bf_px_m", &depth_bf_px_m, "depth residual: focal x virtual baseline [px m]", Range::Positive());
  v.Field("solver", &solver, "Levenberg–Marquardt solver", {"schur_lm", "ceres"});
  v.Field("thread", &thread, "where BA runs", {"auto", "inline", "background"});
  v.Field("thread_nice", &thread_nice, "scheduling niceness of the background BA thread (Linux)", Range::Closed(0, 19));
  v.Field("extraction_yield_ms", &extraction_yield_ms,
          "background BA: longest wait per iteration while a frame is extracted [ms] (0: none)",
          Range::Closed(0.0, 1000.0));
}

void MapCullingOptions::Visit(OptionVisitor& v) {
  v.Field("min_found_ratio", &min_found_ratio, "found / predicted-visible ratio a landmark keeps", Range::Fraction());
  v.Field("min_keyframes", &min_keyframes, "observing keyframes a landmark needs ...", Range::Closed(1, 100));
  v.Field("after_keyframes", &after_keyframes, "... once this many keyframes followed its creation",
          Range::Closed(1, 1000));
}

void MapReuseOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled,
          "bring older keyframes at the same place back into the map (the database of tracker.reloc)");
  v.Field("min_similarity", &min_similarity, "place similarity of a candidate keyframe", Range::Closed(-1.0, 1.0));
  v.Field("max_candidates", &max_candidates, "candidates verified per new keyframe", Range::Closed(1, 100));
  v.Field("min_inliers", &min_inliers, "PnP inliers a candidate needs", Range::AtLeast(6));
  v.Field("max_correction_m", &max_correction_m, "largest position correction an anchor may imply [m]",
          Range::Positive());
  v.Field("max_correction_deg", &max_correction_deg, "largest rotation correction an anchor may imply [deg]",
          Range::Closed(0.0, 180.0));
  v.Field("anchored_share", &anchored_share,
          "share of a new keyframe's map inliers observed by anchors from which it asks for none (1: always asks)",
          Range::Fraction());
}

void MapOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled, "track against a local map with window bundle adjustment");
  v.Field("max_keyframes", &max_keyframes, "keyframes the map keeps", Range::Closed(2, 1000));
  v.Field("detectors", &detectors, "point detectors whose features become landmarks (empty: all)");
  v.Field("local_keyframes", &local_keyframes, "keyframes whose landmarks are projected into a frame",
          Range::Closed(1, 1000));
  v.Field("min_covisible_landmarks", &min_covisible_landmarks, "shared landmarks that make keyframes covisible",
          Range::AtLeast(1));
  v.Field("nearby_keyframes", &nearby_keyframes, "non-covisible keyframes at the same place added to the local map",
          Range::Closed(0, 1000));
  v.Field("nearby_distance_m", &nearby_distance_m, "camera centre distance of a nearby keyframe [m]",
          Range::Positive());
  v.Field("nearby_angle_deg", &nearby_angle_deg, "optical axis angle of a nearby keyframe [deg]",
          Range::Closed(0.0, 180.0));
  v.Field("descriptor_observations", &descriptor_observations,
          "newest observations a landmark's descriptor is chosen from (0: all)", Range::Closed(0, 100000));
  v.Field("fuse_keyframes", &fuse_keyframes, "most covisible keyframes searched for duplicates of a new keyframe's",
          Range::Closed(0, 1000));
  v.Field("min_matches", &min_matches, "landmark inliers the map refinement needs", Range::AtLeast(6));
  v.Field("refine_gate_px", &refine_gate_px, "map refinement gate after the wide pass [sigma px]", Range::Positive());
  v.Nested("search", &search);
  v.Nested("ba", &ba);
  v.Nested("culling", &culling);
  v.Nested("reuse", &reuse);
}

void MapOptions::Validate() const {
  MapOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.map");
  if (max_keyframes < ba.window_keyframes) {
    throw ConfigError("tracker.map.max_keyframes (" + std::to_string(max_keyframes) +
                      ") is smaller than tracker.map.ba.window_keyframes (" + std::to_string(ba.window_keyframes) +
                      ")");
  }
  if (search.max_radius_px < search.radius_px) {
    throw ConfigError("tracker.map.search.max_radius_px: must be >= tracker.map.search.radius_px");
  }
}

}  // namespace mmvo
