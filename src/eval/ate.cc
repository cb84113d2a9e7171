#include "mmvo/eval/ate.h"

#include "mmvo/core/error.h"

namespace mmvo {

Alignment ParseAlignment(const std::string& text) {
  if (text == "se3") return Alignment::kSE3;
  if (text == "sim3") return Alignment::kSim3;
  throw InvalidInput("unknown alignment '" + text + "' (choices: se3, sim3)");
}

std::string AlignmentName(Alignment alignment) { return alignment == Alignment::kSim3 ? "sim3" : "se3"; }

AteResult ComputeAte(const std::vector<Vec3>& est, const std::vector<Vec3>& gt, Alignment alignment) {
  if (est.size() != gt.size() || est.empty()) {
    throw InvalidInput("ATE needs equally long, non-empty associated position lists (got " +
                       std::to_string(est.size()) + " estimate, " + std::to_string(gt.size()) + " ground truth)");
  }
  const UmeyamaResult fit = UmeyamaAlignment(est, gt, alignment == Alignment::kSim3);
  AteResult result;
  result.T_gt_est = fit.T_dst_src;
  result.scale_degenerate = fit.scale_degenerate;
  result.aligned_est.reserve(est.size());
  result.errors_m.reserve(est.size());
  for (size_t k = 0; k < est.size(); ++k) {
    result.aligned_est.push_back(result.T_gt_est * est[k]);
    result.errors_m.push_back((gt[k] - result.aligned_est.back()).norm());
  }
  result.trans_m = ComputeErrorStats(result.errors_m);
  return result;
}

}  // namespace mmvo
