#include "tracking/budget_feedback.h"

#include <algorithm>

namespace mmvo {

BudgetFeedback BudgetFeedbackOf(const FrameResult& r, const std::vector<std::string>& names, size_t num_points,
                                const std::vector<bool>& keyframe_had, const std::string& descriptor,
                                const std::string& line_descriptor) {
  const auto ms = [&](const std::string& key) {
    const auto it = r.stage_ms.find(key);
    return it == r.stage_ms.end() ? 0.0 : it->second;
  };
  const auto count = [&](const std::string& name) {
    const auto it = r.features_by_detector.find(name);
    return it == r.features_by_detector.end() ? 0 : it->second;
  };
  BudgetFeedback f;
  f.feature_scale = r.feature_scale;
  f.tracked = r.state == TrackingState::kTracking && !r.new_origin;
  f.inliers = r.num_inliers;
  f.extraction_ms = ms("extraction");
  f.tracking_ms = std::max(0.0, ms("total") - f.extraction_ms);
  int point_total = 0, line_total = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    if (std::find(r.stages_run.begin(), r.stages_run.end(), names[i]) == r.stages_run.end()) continue;
    (i < num_points ? point_total : line_total) += count(names[i]);
  }
  for (size_t i = 0; i < names.size(); ++i) {
    BudgetStageFeedback b;
    b.ran = std::find(r.stages_run.begin(), r.stages_run.end(), names[i]) != r.stages_run.end();
    b.keyframe_had = i < keyframe_had.size() && keyframe_had[i];
    const auto useful = r.useful_by_detector.find(names[i]);
    b.useful = useful == r.useful_by_detector.end() ? 0.0 : useful->second;
    const bool point = i < num_points;
    const int total = point ? point_total : line_total;
    const double share = total > 0 ? static_cast<double>(count(names[i])) / total : 0.0;
    b.cost_ms = ms("detect." + names[i]) + share * ms("describe." + (point ? descriptor : line_descriptor));
    f.stages.push_back(b);
  }
  return f;
}

}  // namespace mmvo
