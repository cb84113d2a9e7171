// Tracking a frame against the local map (ORB-SLAM2's TrackLocalMap), after the frame -> keyframe
// estimate: the landmarks of the local keyframes (the reference keyframe and its most covisible
// ones) are projected with that estimate and matched by descriptor within a radius that grows
// with the predicted pyramid level and the estimate's uncertainty; then a motion-only refinement
// of T_cam_origin over all landmark matches with CME's residuals (points per octave, the frame's
// lines against the keyframe's 3D segments, the frame's depth) — CME's gated refinement
// (RefinePoseGated, as in its joint arrangement): a pass at the wide robust scale, gating, a final pass.
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/jobs.h"
#include "mmvo/estimation/cme.h"
#include "mmvo/map/local_map.h"
#include "mmvo/map/projection_search.h"

namespace mmvo {

struct MapTrackingInput {
  const FrameFeatures* features = nullptr;
  const std::vector<std::vector<Vec3>>* points_cam = nullptr;  // the frame's depth back-projection (z = 0: none)
  std::vector<LineCorrespondence> lines;                       // matched segments, 3D endpoints in origin coordinates
  Isometry3 T_origin_cam = Isometry3::Identity();              // the frame -> keyframe estimate
  PoseCovariance covariance = PoseCovariance::Zero();          // of T_cam_origin's left perturbation (CME's)
  int reference_keyframe = -1;
  RotationPrior rotation_prior;       // on T_cam_origin's rotation (the IMU's), for the refinement
  const RunJobs* run_jobs = nullptr;  // threads for the projection search (null: the caller's)
};

struct MapTrackingReport {
  bool success = false;  // the refined pose is in T_origin_cam
  std::string failure;
  Isometry3 T_origin_cam = Isometry3::Identity();
  int num_local_keyframes = 0;
  int num_local_landmarks = 0;
  std::vector<int> in_view;            // landmarks predicted visible in the frame
  int num_candidates = 0;              // matches found by projection
  std::vector<LandmarkMatch> inliers;  // matches that are inliers of the refined pose
  CmeReport refinement;
};

// Returns report->success; the refinement needs MapOptions::min_matches inlier points.
// `window`: map.Window(input.reference_keyframe) at the map's current revision (a caller may keep
// it between frames while the revision does not change).
bool TrackLocalMap(const LocalMap& map, const LocalWindow& window, const MapTrackingInput& input,
                   const PinholeCamera& camera, const CmeOptions& cme, MapTrackingReport* report);

}  // namespace mmvo
