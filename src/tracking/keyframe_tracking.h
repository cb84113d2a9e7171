// Internal: frame -> keyframe tracking (SPEC §4–§6), the tracker's first estimate of a frame: the
// keyframe's matchers against the frame's features, the scorer (FEF²), the correspondences with
// keyframe depth, and the motion estimate from the motion prior (PnP-RANSAC, then CME's
// refinement when tracker.cme.enabled).
#pragma once

#include <spdlog/logger.h>

#include <map>
#include <string>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/core/jobs.h"
#include "mmvo/estimation/cme.h"
#include "mmvo/estimation/rotation_prior.h"
#include "mmvo/features/match_scorer.h"
#include "mmvo/tracking/tracker_options.h"
#include "tracking/keyframe.h"

namespace mmvo {

struct KeyframeTrackingInput {
  const Keyframe* keyframe = nullptr;
  Isometry3 T_origin_kf = Isometry3::Identity();    // the keyframe's pose now (the map's, after BA)
  const RgbdFrame* frame = nullptr;                 // its depth serves CME's depth term
  const FrameFeatures* features = nullptr;          // the frame's (after rolling-shutter compensation)
  Isometry3 T_origin_pred = Isometry3::Identity();  // the motion prior (constant velocity or the IMU's)
  RotationPrior rotation_prior;                     // the IMU's prior on R_cam_origin (or none)
  bool keep_lines = false;                          // return the line correspondences (for the map)
  const RunJobs* run_jobs = nullptr;                // matches the sets concurrently (null: one by one)
};

struct KeyframeEstimate {
  bool ok = false;      // T_cam_kf is a visual estimate
  std::string failure;  // why not, when !ok
  Isometry3 T_cam_kf = Isometry3::Identity();
  PoseCovariance covariance = PoseCovariance::Zero();  // CME's (left perturbation of T_cam_kf), else zero
  std::vector<LineCorrespondence> lines;               // keyframe frame (with keep_lines)
  int num_matches = 0;                                 // point matches
  int num_line_matches = 0;
  int num_correspondences = 0;       // point matches with keyframe depth
  int num_line_correspondences = 0;  // line matches with a 3D keyframe segment
  int num_inliers = 0;               // PnP-RANSAC's
  double inlier_rmse_px = 0.0;       // CME's point RMSE when it refined, else PnP's
  // What each detector's features gave: PnP inliers per point detector, line correspondences per
  // line detector; and per point set, then line set, whether the keyframe had features of it.
  std::map<std::string, int> useful_by_detector;
  std::vector<bool> keyframe_had;
  double matching_ms = 0.0, scoring_ms = 0.0, motion_ms = 0.0;
};

KeyframeEstimate TrackAgainstKeyframe(const KeyframeTrackingInput& input, const TrackerOptions& options,
                                      const PinholeCamera& camera, MatchScorer* scorer, spdlog::logger* log);

}  // namespace mmvo
