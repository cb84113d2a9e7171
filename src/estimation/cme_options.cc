#include "mmvo/core/error.h"
#include "mmvo/core/options.h"
#include "mmvo/estimation/cme.h"

namespace mmvo {

void CmeOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled, "run the CME refinement after PnP-RANSAC");
  v.Field("mode", &mode, "arrangement of PnP and refinement", {"sequential", "joint"});
  v.Field("line_residual", &line_residual, "line term", {"distance", "orientation"});
  v.Field("max_iterations", &max_iterations, "LM iterations per pass", Range::AtLeast(1));
  v.Field("line_weight", &line_weight, "line block weight relative to a point block", Range::NonNegative());
  v.Field("depth_bf_px_m", &depth_bf_px_m, "current-depth residual: focal x virtual baseline [px m] (0: off)",
          Range::NonNegative());
  v.Field("octave_sigmas", &octave_sigmas, "point residuals divided by scale_factor^octave");
  v.Field("loss", &loss, "robust loss per residual block", {"huber", "cauchy", "none"});
  v.Field("loss_scale_px", &loss_scale_px, "robust loss scale [px]", Range::Positive());
  v.Field("inlier_threshold_px", &inlier_threshold_px, "inlier residual norm [px]", Range::Positive());
  v.Field("gate_px", &gate_px, "joint mode gate after the wide pass [px]", Range::Positive());
  v.Field("wide_scale_factor", &wide_scale_factor, "joint mode wide-pass scale factor", Range::AtLeast(1.0));
  v.Field("min_points", &min_points, "points needed for a refinement", Range::AtLeast(3));
  v.Field("min_lines", &min_lines, "lines needed for a refinement", Range::AtLeast(3));
  v.Field("initial_lambda", &initial_lambda, "initial LM damping", Range::Positive());
  v.Field("min_step_norm", &min_step_norm, "step-size convergence threshold [m, rad]", Range::Positive());
  v.Field("min_relative_decrease", &min_relative_decrease, "relative cost-decrease convergence threshold",
          Range::Positive());
}

void CmeOptions::Validate() const {
  CmeOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.cme");
  if (gate_px < loss_scale_px) {
    throw ConfigError("tracker.cme.gate_px: must be >= tracker.cme.loss_scale_px (" + std::to_string(loss_scale_px) +
                      ")");
  }
}

}  // namespace mmvo
