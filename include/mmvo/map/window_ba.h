// Sliding-window bundle adjustment (Ceres): the poses of the newest keyframes and the landmarks
// they observe, against every observation of those landmarks; keyframes outside the window that
// observe them hold the gauge (fixed). Residuals per observation, in units of the keypoint's
// sigma (scale_factor^octave px): the reprojection (2 rows) and, where the keyframe has depth
// there, the depth as a virtual disparity bf (1/z_meas - 1/z) (1 row) — ORB-SLAM2's RGB-D edge —
// under a Huber loss at sqrt(chi²). A first pass is followed by a second without the observations
// that fail the chi² test (or lie behind the camera), which are reported as outliers.
//
// The problem is a self-contained copy (BuildWindowProblem), so the solve may run on another
// thread while the tracker goes on; ApplyWindowResult takes the result into the map.
#pragma once

#include <atomic>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/pose.h"
#include "mmvo/estimation/rotation_prior.h"
#include "mmvo/map/local_map.h"
#include "mmvo/map/map_options.h"

namespace mmvo {

struct BaObservation {
  int keyframe_id = -1;
  int landmark_id = -1;
  Vec2 normalised = Vec2::Zero();  // undistorted normalised image coordinates of the keypoint
  double inv_sigma = 1.0;          // 1 / scale_factor^octave [1/px]
  double depth_m = 0.0;            // keyframe depth at the keypoint (0: none)
};

// A relative-rotation term between two keyframes of the problem: `prior` on R_from_to (its
// R_target_source), residual L Log(R_from_to^T R_from R_to^T) (R_k = R_kf_origin), plain least
// squares.
struct BaRotationTerm {
  int from = -1, to = -1;
  RotationPrior prior;
};

struct BaProblem {
  std::map<int, Isometry3> T_origin_kf;  // every keyframe involved
  std::vector<int> fixed;                // keyframes held constant (sorted)
  std::map<int, Vec3> landmarks;         // p_origin
  std::vector<BaObservation> observations;
  std::vector<BaRotationTerm> rotation_priors;  // the gyro's, between consecutive keyframes
  double focal_px = 1.0;                        // normalised residuals to pixels
  int newest_keyframe = -1;

  bool IsFixed(int keyframe_id) const;
};

struct BaResult {
  bool success = false;
  std::string failure;
  int newest_keyframe = -1;
  std::map<int, Isometry3> T_origin_kf;  // the optimised (window) keyframes
  std::map<int, Vec3> landmarks;
  std::vector<std::pair<int, int>> outliers;  // (landmark id, keyframe id)
  int num_keyframes = 0;                      // in the problem, fixed included
  int num_fixed = 0;
  int num_observations = 0;
  int iterations = 0;
  double initial_cost = 0.0;  // Ceres cost at the start of the first pass
  double final_cost = 0.0;    // ... at the end of the last pass
  double solve_ms = 0.0;
  double cpu_ms = 0.0;  // the solving thread's CPU time for it (waits excluded)
};

// The window ending at the map's newest keyframe: its ba.window_keyframes newest keyframes, the
// landmarks they observe that at least two keyframes observe (a landmark seen once constrains no
// pose), all observations of those landmarks, and the gyro's rotation between keyframes of the
// problem where they carry one (MapKeyframe::gyro). Without a keyframe outside the window among the
// observers, the oldest window keyframe is fixed.
BaProblem BuildWindowProblem(const LocalMap& map, const PinholeCamera& camera);

// Solves the problem (single-threaded: the same problem gives the same result). `cancel`, when
// given and set, stops the solve early (result.success = false). `hold`, when given: at each
// iteration boundary and before each residual evaluation the solve waits while *hold > 0, up to
// options.extraction_yield_ms in all per iteration; the waiting changes when the result is ready,
// never the result.
BaResult SolveWindowBa(const MapBaOptions& options, const BaProblem& problem, const std::atomic<bool>* cancel = nullptr,
                       const std::atomic<int>* hold = nullptr);

// Writes poses and positions into the map, drops the outlier observations and moves what the
// solve did not see along with the keyframes it did: keyframes newer than the problem with the
// newest window keyframe's correction, landmarks outside the problem with their first
// observer's. Returns the correction T_new_old (origin frame) of each keyframe that moved.
std::map<int, Isometry3> ApplyWindowResult(const BaResult& result, LocalMap* map);

}  // namespace mmvo
