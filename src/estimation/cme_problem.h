// Internal to CME: the prepared problem, the robust losses, one evaluation's normal equations, and
// the point pass that dominates its cost (cme_point_pass.cc). cme.cc runs Levenberg–Marquardt on them.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "estimation/cme_residuals.h"
#include "mmvo/core/error.h"
#include "mmvo/estimation/rotation_prior.h"

namespace mmvo::cme_internal {

enum class Loss { kHuber, kCauchy, kNone };

inline Loss ParseLoss(const std::string& s) {
  if (s == "huber") return Loss::kHuber;
  if (s == "cauchy") return Loss::kCauchy;
  if (s == "none") return Loss::kNone;
  throw ConfigError("tracker.cme.loss: unknown value '" + s + "'");
}

// Robust cost of a block with squared norm `s` [px²].
inline double Rho(Loss loss, double k, double s) {
  switch (loss) {
    case Loss::kHuber: {
      const double e = std::sqrt(s);
      return e <= k ? s : 2.0 * k * e - k * k;
    }
    case Loss::kCauchy:
      return k * k * std::log1p(s / (k * k));
    case Loss::kNone:
      return s;
  }
  return s;
}

// IRLS weight rho'(s) for a block with norm e [px].
inline double IrlsWeight(Loss loss, double k, double e) {
  switch (loss) {
    case Loss::kHuber:
      return e <= k ? 1.0 : k / e;
    case Loss::kCauchy:
      return 1.0 / (1.0 + (e * e) / (k * k));
    case Loss::kNone:
      return 1.0;
  }
  return 1.0;
}

// Invalid blocks (behind the camera) are charged as if they had this error, so that LM cannot
// lower the cost by pushing points behind the camera.
constexpr double kInvalidErrorPx = 1000.0;

struct Problem {
  std::vector<PreparedPoint> points;
  std::vector<int> point_ids;           // index into CmeInput::points_source
  std::vector<double> point_inv_sigma;  // 1 / CmeInput::point_sigma_px (1 without)
  std::vector<double> point_depth_m;    // CmeInput::depth_target_m (0: none)
  double depth_bf_px_m = 0.0;           // 0: no depth blocks
  std::vector<PreparedLine> lines;
  std::vector<int> line_ids;  // index into CmeInput::lines
  std::vector<char> point_active, line_active;
  double focal_px = 1.0;
  bool orientation = false;
  double line_weight = 1.0;
  RotationPrior rotation_prior;
};

// Everything one pass over the blocks at T gives: the robust cost, the normal equations with the
// IRLS weights of T, and the weighted residual sum of squares the covariance is scaled by.
struct Evaluation {
  double cost = 0.0;
  Mat6 H = Mat6::Zero();
  Vec6 g = Vec6::Zero();
  double weighted_ss = 0.0;  // sum of w_i e_i² over the valid blocks [px²]
  int rows = 0;              // residual rows of the valid blocks
};

// Adds the active point blocks of `p` at T, each followed by its depth block (when the problem has
// depth and the point a measured depth), to *e: their robust cost and, with `normal_equations`, JᵀWJ,
// JᵀWr, the weighted sum of squares and the row count. The residuals and Jacobians of PointBlock
// and DepthBlock (in units of the point's sigma), written out for the two fixed block shapes and
// accumulated into the lower triangle of H only, then mirrored: the pass LM runs some 20 times a
// frame over ~1,000 points.
void AddPointBlocks(const Problem& p, const Isometry3& T, Loss loss, double k, bool normal_equations, Evaluation* e);

}  // namespace mmvo::cme_internal
