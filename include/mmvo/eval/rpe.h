// Relative pose error (Sturm et al., "A Benchmark for the Evaluation of RGB-D SLAM Systems", IROS
// 2012) over a fixed interval Δ, in frames or seconds.
//
// Two conventions for the error of a pair (i, j), P = estimate, Q = ground truth:
//   evo        E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j)   (the thesis's Eq. 5.1, evo's default)
//   tum-script E = (P_i^-1 P_j) (Q_i^-1 Q_j)^-1   (what TUM's evaluate_rpe.py computes)
// Their rotation angles are always equal (the two are conjugate); the translations differ when the
// relative motion rotates.
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/pose.h"
#include "mmvo/eval/error_stats.h"

namespace mmvo {

enum class RpeConvention { kEvo, kTumScript };

// "evo" / "tum-script"; throws InvalidInput naming the text and the choices.
RpeConvention ParseRpeConvention(const std::string& text);
std::string RpeConventionName(RpeConvention convention);

struct RpeDelta {
  double value = 1.0;  // frames (a positive integer) or seconds (> 0)
  bool in_seconds = true;
  std::string ToString() const;  // "30f", "1s", "0.5s"
};

// Parses "30f" (frames), "1s" / "0.5s" (seconds). Throws InvalidInput naming the text.
RpeDelta ParseRpeDelta(const std::string& text);

// The error transform of one pair under `convention`.
Isometry3 RelativePoseError(const Isometry3& P_i, const Isometry3& P_j, const Isometry3& Q_i, const Isometry3& Q_j,
                            RpeConvention convention);

struct RpePair {
  int i = 0, j = 0;            // indices into the pose lists given to ComputeRpe
  double trans_error_m = 0.0;  // |trans(E)|
  double rot_error_deg = 0.0;  // angle(E)
};

struct RpeResult {
  ErrorStats trans_m;  // translational, metres per Δ
  ErrorStats rot_deg;  // rotational, degrees per Δ
  std::vector<RpePair> pairs;
};

// Pairs (i, j) over increasing `stamps_s`: for frames j = i + Δ; for seconds j is the stamp closest
// to t_i + Δ, and i is skipped when that stamp is farther than `tolerance_s` from t_i + Δ.
std::vector<std::pair<int, int>> RpePairIndices(const std::vector<double>& stamps_s, const RpeDelta& delta,
                                                double tolerance_s);

// Half the median interval between successive stamps (0 for fewer than two stamps): the default
// tolerance for Δ in seconds.
double HalfMedianInterval(const std::vector<double>& stamps_s);

// Errors over `est` and `gt`, associated pose lists of one coordinate origin (est[k] with gt[k],
// stamps taken from est). tolerance_s <= 0 means HalfMedianInterval of the estimate stamps.
// InvalidInput when the sizes differ. No pairs is not an error here (the result is empty).
RpeResult ComputeRpe(const Trajectory& est, const Trajectory& gt, const RpeDelta& delta, RpeConvention convention,
                     double tolerance_s = 0.0);

// Recomputes the statistics of `result` from its pairs (after concatenating results).
void UpdateRpeStats(RpeResult* result);

}  // namespace mmvo
