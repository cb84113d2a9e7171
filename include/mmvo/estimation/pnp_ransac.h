// Absolute pose from 3D–2D correspondences: PnP inside RANSAC, then Levenberg–Marquardt on the
// inliers (SPEC §6). Free function: options in, pose and report out. Each hypothesis is a minimal
// P3P solve (Persson and Nordberg's Lambda Twist, estimation/p3p.h) on three sampled correspondences,
// the fourth choosing among its solutions.
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/options.h"
#include "mmvo/core/pose.h"

namespace mmvo {

struct PnpRansacOptions {
  int max_iterations = 300;          // RANSAC iteration cap
  double max_reprojection_px = 3.0;  // inlier threshold on the reprojection error [px]
  double confidence = 0.999;         // stop when this probability of an outlier-free sample is reached
  int min_inliers = 15;              // fewer inliers than this: no consensus
  int seed = 7;                      // RANSAC sampling seed (deterministic runs)
  bool use_prior_hypothesis = true;  // score the motion prior as a hypothesis before sampling
  int refine_iterations = 2;         // rounds of inlier re-selection + LM refinement
  // Draw hypotheses from the first sample_first correspondences only (0: all); the tracker sets it
  // from the scorer's ranking (FEF² `selection: sampling`), consensus still counts all of them.
  int sample_first = 0;

  void Visit(OptionVisitor& v);
  void Validate() const;
};

struct PnpReport {
  bool success = false;
  int num_correspondences = 0;
  int num_inliers = 0;
  int iterations = 0;           // RANSAC hypotheses drawn
  double inlier_rmse_px = 0.0;  // reprojection RMSE over the final inliers
  bool prior_was_best = false;  // the motion prior beat every sampled hypothesis
  std::vector<int> inliers;     // indices into the correspondence arrays
  std::string failure;          // why it failed, when !success
};

// Estimates T_target_source, the pose that maps `points_source` (metres, source camera frame) into
// the target camera, from their observations `pixels_target` (distorted pixels of `camera`).
// `T_target_source_prior` is the motion prior (constant velocity or IMU). Returns report.success.
bool EstimatePosePnpRansac(const PnpRansacOptions& options, const std::vector<Vec3>& points_source,
                           const std::vector<Vec2>& pixels_target, const PinholeCamera& camera,
                           const Isometry3& T_target_source_prior, Isometry3* T_target_source, PnpReport* report);

}  // namespace mmvo
