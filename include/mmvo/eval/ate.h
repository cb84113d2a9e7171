// Absolute trajectory error: translational distance between ground-truth positions and the
// estimate positions after the best rigid (SE(3)) or similarity (Sim(3)) alignment.
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/pose.h"
#include "mmvo/eval/error_stats.h"
#include "mmvo/eval/umeyama.h"

namespace mmvo {

enum class Alignment { kSE3, kSim3 };

// "se3" / "sim3"; throws InvalidInput naming the text and the choices.
Alignment ParseAlignment(const std::string& text);
std::string AlignmentName(Alignment alignment);

struct AteResult {
  ErrorStats trans_m;             // over the per-pose distances, metres
  std::vector<double> errors_m;   // |gt_k - aligned_est_k| per pose
  Similarity3 T_gt_est;           // the alignment (estimate world -> ground-truth world)
  bool scale_degenerate = false;  // see UmeyamaResult
  std::vector<Vec3> aligned_est;  // T_gt_est * est_k
};

// `est` and `gt` are associated positions (est[k] belongs with gt[k]). InvalidInput when the sizes
// differ or the lists are empty.
AteResult ComputeAte(const std::vector<Vec3>& est, const std::vector<Vec3>& gt, Alignment alignment);

}  // namespace mmvo
