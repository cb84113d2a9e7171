// Options of the local map (YAML section `tracker.map`): landmarks, tracking against the local
// map, the sliding-window bundle adjustment and culling. Defaults follow ORB-SLAM2's choices where
// it has one (search radius, descriptor thresholds, chi² gates, culling ratios); each field says
// where its value comes from.
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/options.h"

namespace mmvo {

// Matching landmarks to a frame's features by projection (ORB-SLAM2's SearchByProjection).
struct MapSearchOptions {
  // Radius at pyramid level 0 [px], multiplied by scale_factor^level of the predicted level: a
  // keypoint of level k is located to scale_factor^k px. ORB-SLAM2: 4 px (2.5 when seen head-on).
  double radius_px = 4.0;
  // The frame pose's uncertainty widens the radius by this many standard deviations of the
  // landmark's projected position (from the frame -> keyframe estimate's covariance).
  double pose_sigmas = 3.0;
  double max_radius_px = 40.0;        // the radius never exceeds this [px]
  int max_descriptor_distance = 100;  // Hamming bits of 256 (ORB-SLAM2's TH_HIGH)
  double ratio = 0.8;                 // best / second-best distance above this: ambiguous, no match
  int level_window = 1;               // candidate keypoints within this many levels of the predicted one
  double max_view_angle_deg = 60.0;   // viewing direction vs the landmark's mean one (ORB-SLAM2: 60°)
  // Fusion of duplicates between keyframes: a stricter descriptor distance (ORB-SLAM2's TH_LOW).
  int fuse_max_descriptor_distance = 50;

  void Visit(OptionVisitor& v);
};

// Sliding-window bundle adjustment (Ceres).
struct MapBaOptions {
  bool enabled = true;       // false: the map tracks, but keyframe poses are not refined
  int window_keyframes = 8;  // newest keyframes whose poses are optimised
  // First pass with the robust loss, then observations failing the chi² test are dropped and the
  // second pass runs without them (ORB-SLAM2's local BA: 5 + 10 iterations).
  int first_pass_iterations = 5;
  int second_pass_iterations = 10;
  // chi² at 95 % for 2 (reprojection) and 3 (reprojection + depth) dimensions, in units of the
  // keypoint's sigma (scale_factor^octave px); the Huber scale is their square root (ORB-SLAM2).
  double chi2_reprojection = 5.991;
  double chi2_reprojection_depth = 7.815;
  // Depth as a virtual stereo disparity, bf (1/z_meas - 1/z) [px]: focal length x virtual
  // baseline [px m] (ORB-SLAM2's TUM value; the same term as tracker.cme.depth_bf_px_m).
  double depth_bf_px_m = 40.0;
  // The Levenberg–Marquardt solver: schur_lm (MMVO's own, fixed-size blocks and the landmarks
  // eliminated by their 3x3 blocks; about a third of ceres' time) or ceres (ceres::Problem with
  // DENSE_SCHUR, the reference). The same residuals, loss and trust-region rules; results agree to
  // the solvers' tolerances.
  std::string solver = "schur_lm";
  // Where BA runs: inline (in the frame that made the keyframe: deterministic), background (own
  // thread, result taken at a frame boundary: never delays a frame) or auto (background when the
  // tracker is told its feed is live or pipelined, Tracker::SetConcurrentMapping, else inline).
  std::string thread = "auto";
  // The background thread's niceness (Linux: setpriority of the thread; elsewhere ignored). It
  // only uses the CPU the frame threads leave: on two cores, extraction and tracking keep theirs
  // and the solve takes longer instead of delaying frames. 0: the frame threads' priority.
  int thread_nice = 10;
  // The background solve waits while the tracker extracts a frame, at its iteration boundaries and
  // between its residual evaluations (not inside a linear solve), up to this long [ms] in all per
  // iteration (0: never waits): on two cores its work then falls between the frames' extractions
  // instead of slowing them. Inline solves never wait.
  double extraction_yield_ms = 20.0;

  void Visit(OptionVisitor& v);
};

// When landmarks leave the map (ORB-SLAM2's MapPointCulling).
struct MapCullingOptions {
  double min_found_ratio = 0.25;  // found / predicted visible below this: the landmark goes
  // A landmark observed by fewer than min_keyframes keyframes once this many keyframes have been
  // added after its creation goes (ORB-SLAM2 RGB-D: seen by one keyframe only, after 2).
  int min_keyframes = 2;
  int after_keyframes = 2;

  void Visit(OptionVisitor& v);
};

// Map reuse (YAML section `tracker.map.reuse`): at each new keyframe, the keyframe database
// (tracker.reloc) is asked for older keyframes of the origin that see the same place and have left
// the map; the most similar one that verifies (descriptor matches, PnP-RANSAC, the depth check of
// relocalisation) and whose pose agrees with the new keyframe's within the max_correction bounds
// comes back into the map as an anchor: its depth-valid features become landmarks again (those it
// shares with the new keyframe merged into its own), and the window bundle adjustment holds it fixed
// (it is older than the window). A camera that comes back tracks against what it mapped there.
// A new keyframe already tracked against anchors (anchored_share of its map inliers observed by
// one) asks for none.
struct MapReuseOptions {
  // The keyframe database and place descriptor are tracker.reloc's (max_memory_mb, place, the
  // matching and depth-check options); they exist with either enabled.
  bool enabled = false;
  // Place similarity a database keyframe needs to be a candidate (the place descriptor's measure;
  // tracker.reloc.min_similarity is 0.2 for a lost frame, which has nothing better to try).
  double min_similarity = 0.3;
  int max_candidates = 2;  // verified per new keyframe, most similar first; one anchor at most comes back
  // PnP inliers a candidate needs (tracker.reloc.min_inliers is 30 for a lost frame): its inliers
  // become shared landmarks, and a weak consensus would merge wrong ones.
  int min_inliers = 60;
  // The anchor's verified pose of the new keyframe and its tracked pose differ by at most this
  // much: the drift a revisit may undo. More is a wrong place, or a loop the back-end must close.
  double max_correction_m = 0.3;
  double max_correction_deg = 10.0;
  // A new keyframe whose map inliers are this share or more landmarks an anchor observes is
  // tracked against the older map already: it asks for no anchor (1: always asks).
  double anchored_share = 0.8;

  void Visit(OptionVisitor& v);
};

struct MapOptions {
  bool enabled = false;  // track against a local map and refine it by bundle adjustment
  // Keyframes the map keeps (memory bound); the oldest leaves first, and its landmarks with it
  // when no other keyframe observes them. At least ba.window_keyframes.
  int max_keyframes = 30;
  // Point detectors (features.detectors names) whose features become landmarks; empty: all. The
  // map's cost (projection search, refinement, bundle adjustment) grows with its landmarks.
  std::vector<std::string> detectors;
  // Keyframes whose landmarks are projected into each frame: the reference keyframe and its most
  // covisible ones (shared landmarks), at most this many.
  int local_keyframes = 10;
  int min_covisible_landmarks = 15;  // keyframes sharing fewer landmarks are not covisible (ORB-SLAM2: 15)
  // Beyond the covisible ones, up to this many keyframes that look at the same place — camera
  // centre within nearby_distance_m of the reference keyframe's, optical axes within
  // nearby_angle_deg — nearest first: how a camera that comes back finds the landmarks it left
  // (no shared landmark links them yet). 0: covisibility only.
  int nearby_keyframes = 0;
  double nearby_distance_m = 0.5;
  double nearby_angle_deg = 30.0;
  // A landmark's descriptor is the one of its observations with the least median Hamming distance
  // to the others (ORB-SLAM2's), chosen among its newest this many observations (0: all). The
  // choice costs O(n²) per landmark and runs for each landmark a keyframe touches: on a camera
  // that keeps coming back, landmarks reach 60 observers and all of them cost ~30 ms a keyframe;
  // 16 keeps the appearance the camera sees now.
  int descriptor_observations = 16;
  // Fusion of a new keyframe's duplicates searches its most covisible keyframes, at most this
  // many, and the previous keyframe (ORB-SLAM2 searches 10 for RGB-D, in its mapping thread). Each
  // one costs ~0.7 ms of the keyframe's frame.
  int fuse_keyframes = 2;
  // The motion-only refinement over the landmark matches replaces the frame -> keyframe pose only
  // with at least this many inliers (ORB-SLAM2 counts tracking as good from 30).
  int min_matches = 30;
  // The refinement's gate after its wide pass [px, in units of the keypoint's sigma]: matches
  // farther off leave before the final pass. CME's joint-mode gate (tracker.cme.gate_px); measured
  // on fr1/rpy against ORB-SLAM2's sqrt(5.991) = 2.45 (RPE 0.0354, ATE 0.0310) and 4 (0.0341,
  // 0.0288): 6 gives 0.0331, 0.0282; fr1/xyz does not change. (Gating once at the frame ->
  // keyframe pose and a single pass saves ~1 ms a frame but gave fr1/rpy RPE 0.0389.)
  double refine_gate_px = 6.0;
  MapSearchOptions search;
  MapBaOptions ba;
  MapCullingOptions culling;
  MapReuseOptions reuse;

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming tracker.map.<key>
};

}  // namespace mmvo
