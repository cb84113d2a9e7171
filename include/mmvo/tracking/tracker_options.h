// The `tracker:` section of a pipeline configuration: every stage's options.
#pragma once

#include "mmvo/core/options.h"
#include "mmvo/estimation/cme.h"
#include "mmvo/estimation/pnp_ransac.h"
#include "mmvo/features/extractor.h"
#include "mmvo/features/matcher.h"
#include "mmvo/imu/imu_options.h"
#include "mmvo/map/map_options.h"
#include "mmvo/reloc/reloc_options.h"
#include "mmvo/tracking/budget.h"
#include "mmvo/tracking/keyframe_selector.h"
#include "mmvo/tracking/scoring.h"

namespace mmvo {

struct DepthOptions {
  double min_depth_m = 0.3;           // closer measurements are ignored [m]
  double max_depth_m = 6.0;           // farther measurements are ignored [m]
  double max_relative_spread = 0.05;  // 3x3 depth spread / depth above this: an edge, ignored
  // Line segments (3D endpoints for CME's line term): depth sampled at line_samples points along
  // the segment, at least line_min_samples of them valid and within line_max_offset_m +
  // line_max_offset_ratio * depth of one 3D line.
  int line_samples = 9;
  int line_min_samples = 4;
  double line_edge_offset_px = 2.0;     // at a depth edge, depth is also looked up this far to each side [px]
  double line_max_offset_m = 0.02;      // [m]
  double line_max_offset_ratio = 0.02;  // [m per m of depth]

  void Visit(OptionVisitor& v);
  void Validate() const;
};

// Loss of tracking (not CME's robust loss, tracker.cme.loss): how long a frame may go without a
// visual pose before a new origin starts, and what anchors one.
struct TrackingLossOptions {
  double max_predicted_s = 0.5;    // predicted-only time before loss of tracking [s]
  int min_keyframe_points = 50;    // depth-valid features needed to anchor a keyframe / origin
  bool retry_last_tracked = true;  // a failed visual pose is retried against the newest tracked frame

  void Visit(OptionVisitor& v);
  void Validate() const;
};

// The `tracker:` section of a pipeline configuration.
struct TrackerOptions {
  FeatureOptions features;
  MatcherOptions matcher;       // section `matcher:` (points)
  MatcherOptions line_matcher;  // section `line_matcher:` (lines; methods of CreateLineMatcher)
  ScoringOptions scoring;       // section `scoring:` (FEF² plugs in here)
  PnpRansacOptions pnp;
  CmeOptions cme;  // section `cme:` (collaborated motion estimation, SPEC §6)
  KeyframeOptions keyframe;
  DepthOptions depth;
  // Rolling-shutter compensation (tracking/rolling_shutter.h): with a camera whose readout_ms > 0,
  // every keypoint and line endpoint is moved to where the camera at the frame's timestamp would
  // have seen it, using the constant-velocity motion prior. No effect on global-shutter cameras.
  bool rolling_shutter = false;
  TrackingLossOptions loss;  // section `loss:` (loss of tracking)
  MapOptions map;            // section `map:` (local map and window bundle adjustment)
  RelocOptions reloc;        // section `reloc:` (keyframe database, relocalisation)
  ImuOptions imu;            // section `imu:` (gyro / accelerometer, when the input has them)
  // Time per frame [ms] for the dynamic feature composition (budget.h): 0 = off, -1 = the frame
  // period; the controller's settings in section `budget:`.
  double budget_ms = 0.0;
  BudgetOptions budget;

  void Visit(OptionVisitor& v);
  void Validate() const;
};

}  // namespace mmvo
