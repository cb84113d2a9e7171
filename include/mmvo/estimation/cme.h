// Collaborated motion estimation (CME, SPEC §6, thesis §3.2.2/§4.5): a robust Levenberg–Marquardt
// refinement of T_target_source over point reprojection errors together with a line term over
// matched line segments. Free functions: options in, pose and report out. Eigen only.
//
// Residuals (all in undistorted normalised image coordinates, scaled to pixels by the mean focal
// length, so one robust scale in px serves both kinds):
//  - point: projected keyframe point minus the observed (undistorted) point, a 2-vector;
//  - line, `line_residual: distance` (default): signed perpendicular distances of the two projected
//    keyframe endpoints to the infinite line through the current segment, a 2-vector. It measures
//    the segment's orientation (the difference of the two distances over the length is the sine of
//    the angle) and its offset, is sign-free and, unlike endpoint-to-endpoint errors, is unaffected
//    by where the detector happened to cut the segment along its direction — LSD endpoints are
//    unstable along the line, their direction is not.
//  - line, `line_residual: orientation`: the thesis's pure orientation term, sin(angle between the
//    projected and the observed direction) times half the observed length in px (the perpendicular
//    endpoint displacement a rotation about the midpoint by that angle would cause), a scalar.
//
// Parametrisation: left perturbation in the target camera frame, xi = (rho [m], phi [rad]):
//   T <- Delta(xi) * T,  Delta(xi) = [ExpSO3(phi) | rho],  so p_target <- ExpSO3(phi) p_target + rho.
// It agrees with the SE(3) exponential to first order; the covariance below uses this ordering.
//
// Arrangements (`mode`):
//  - sequential (the thesis): PnP-RANSAC on the points, then the refinement over the PnP inliers and
//    all matched lines, started at the PnP pose.
//  - joint (the thesis's §6 suggestion): the lines take part in deciding the inlier set. All points
//    and lines enter one robust LM, started from the better (lower robust cost) of the PnP pose and
//    the motion prior; a first pass at a wide robust scale is followed by gating (blocks whose
//    residual exceeds `gate_px` are dropped) and a final pass at `loss_scale_px`. It also runs when
//    PnP-RANSAC fails, so lines can carry a frame with too few points.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/options.h"
#include "mmvo/core/pose.h"
#include "mmvo/estimation/pnp_ransac.h"
#include "mmvo/estimation/rotation_prior.h"

namespace mmvo {

// YAML section `tracker.cme`.
struct CmeOptions {
  bool enabled = true;                     // false: EstimatePoseCme returns the PnP-RANSAC pose as is
  std::string mode = "sequential";         // sequential | joint (see above)
  std::string line_residual = "distance";  // distance | orientation (see above)
  int max_iterations = 30;                 // LM iterations per pass (rejected steps count)
  double line_weight = 1.0;                // weight of a line block relative to a point block
  // Point residuals in units of their keypoint's location uncertainty, scale_factor^octave px
  // (a keypoint of pyramid level k is quantised to that level's pixels).
  bool octave_sigmas = true;
  // The current frame's depth at each point as a virtual stereo disparity residual (ORB-SLAM2's
  // RGB-D term), bf (1/z_meas - 1/z) px: bf [px m] = focal length x virtual baseline; 0 turns it off.
  double depth_bf_px_m = 0.0;
  // huber | cauchy | none, applied per residual block (IRLS). Cauchy by default: it redescends, so
  // gross outliers stop pulling; Huber keeps a few-mm bias at 20 % outliers (see cme_test.cc).
  std::string loss = "cauchy";
  double loss_scale_px = 1.5;            // robust loss scale [px]
  double inlier_threshold_px = 3.0;      // final residual norm counting a block as inlier [px]
  double gate_px = 6.0;                  // joint mode: drop blocks above this after the wide pass [px]
  double wide_scale_factor = 4.0;        // joint mode: first pass uses loss_scale_px times this
  int min_points = 6;                    // refinement needs this many points ...
  int min_lines = 4;                     // ... or this many lines
  double initial_lambda = 1e-4;          // LM damping, relative to diag(JᵀWJ)
  double min_step_norm = 1e-9;           // converged when |xi| falls below this [m, rad]
  double min_relative_decrease = 1e-10;  // converged when the cost drops by less than this share

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming tracker.cme.<key>
};

// A matched line segment: the keyframe segment's endpoints back-projected with the keyframe depth
// (keyframe camera frame, metres) and the current segment's endpoints (distorted pixels, e.g.
// KeyLine::startPointX/Y and endPointX/Y). Endpoints need not correspond: only the current
// segment's supporting line is used.
struct LineCorrespondence {
  Vec3 start_source = Vec3::Zero();  // [m]
  Vec3 end_source = Vec3::Zero();    // [m]
  Vec2 start_px = Vec2::Zero();      // [px], distorted
  Vec2 end_px = Vec2::Zero();        // [px], distorted
};

struct CmeInput {
  std::vector<Vec3> points_source;  // keyframe points, keyframe camera frame [m]
  std::vector<Vec2> pixels_target;  // their observations in the current image, distorted [px]
  std::vector<LineCorrespondence> lines;
  // Per point, the standard deviation of its observation [px] (e.g. scale_factor^octave of the
  // current keypoint); residuals are divided by it. Empty: 1 px for every point.
  std::vector<double> point_sigma_px;
  // Per point, the current frame's depth at its observation [m] (0: none), for the depth term
  // (CmeOptions::depth_bf_px_m). Empty: no depth term.
  std::vector<double> depth_target_m;
  RotationPrior rotation_prior;  // on R_target_source; not enabled: no prior

  // The points at `indices` (with their sigmas and depths), every line and the prior.
  CmeInput WithPoints(const std::vector<int>& indices) const;
};

struct CmeReport {
  bool success = false;             // the refinement ran and produced the pose
  std::string failure;              // why not, when !success
  std::string mode;                 // arrangement that ran
  bool started_from_prior = false;  // joint mode: the motion prior beat the PnP pose as start
  int iterations = 0;               // LM iterations over all passes
  bool converged = false;           // a convergence test fired before max_iterations
  int num_points = 0;               // point blocks entering the refinement
  int num_lines = 0;                // line blocks entering the refinement
  double initial_cost = 0.0;        // robust cost at the start pose, final pass's loss and blocks [px²]
  double final_cost = 0.0;          // robust cost at the result [px²]
  double point_rmse_px = 0.0;       // RMSE of the inlier point residuals [px]
  double line_rmse_px = 0.0;        // RMSE of the inlier line residuals [px]
  int num_inlier_points = 0;        // residual norm <= inlier_threshold_px at the result
  int num_inlier_lines = 0;
  std::vector<int> inlier_points;  // indices into CmeInput::points_source
  std::vector<int> inlier_lines;   // indices into CmeInput::lines
  // Covariance of xi = (rho [m], phi [rad]) at the result: sigma² (JᵀWJ)⁻¹, with sigma² [px²] the
  // IRLS-weighted residual variance (weighted sum of squares over rows - 6) and J in px per unit
  // of xi. Zero when !success.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

// Refines `*T_target_source` (in: start pose, out: refined pose) over every correspondence of
// `input`, with the robust LM described above (one pass at loss_scale_px; `mode` is not used).
// Returns report->success; on failure *T_target_source is left unchanged.
bool RefinePoseCme(const CmeOptions& options, const CmeInput& input, const PinholeCamera& camera,
                   Isometry3* T_target_source, CmeReport* report);

// The joint arrangement's refinement, started at `*T_target_source`: a pass at the wide robust
// scale (loss_scale_px x wide_scale_factor) over every block, then every block whose residual
// exceeds `gate_px` is dropped and a final pass at loss_scale_px runs over the rest. Returns
// report->success (report->inlier_points index `input`); on failure *T_target_source is left
// unchanged. EstimatePoseCme's joint mode (gate_px = options.gate_px) and tracking against the
// local map (its own gate) both refine this way.
bool RefinePoseGated(const CmeOptions& options, double gate_px, const CmeInput& input, const PinholeCamera& camera,
                     Isometry3* T_target_source, CmeReport* report);

// The standard deviation of a point observation of pyramid level `octave` [px]: OctaveSigmaPx
// with options.octave_sigmas, else 1.
double PointSigmaPx(const CmeOptions& options, double scale_factor, int octave);

// The whole motion estimate in the configured arrangement: PnP-RANSAC on the points, then CME
// (`options.mode`). Returns true when *T_target_source holds a visual estimate (from CME, or from
// PnP-RANSAC alone when CME is disabled or fails); `pnp_report` is PnP-RANSAC's report.
bool EstimatePoseCme(const CmeOptions& options, const PnpRansacOptions& pnp_options, const CmeInput& input,
                     const PinholeCamera& camera, const Isometry3& T_target_source_prior, Isometry3* T_target_source,
                     CmeReport* report, PnpReport* pnp_report);

}  // namespace mmvo
