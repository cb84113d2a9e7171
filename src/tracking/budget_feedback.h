// Internal: what the time budget's controller (budget_controller.h) learns from a tracked frame.
#pragma once

#include <string>
#include <vector>

#include "mmvo/tracking/frame_processor.h"
#include "tracking/budget_controller.h"

namespace mmvo {

// Per stage (the controller's `names`, point stages first) whether it ran, whether the keyframe
// had its features (`keyframe_had`, KeyframeEstimate's), what they gave and what they cost
// (detection plus a share of the description by feature count).
BudgetFeedback BudgetFeedbackOf(const FrameResult& r, const std::vector<std::string>& names, size_t num_points,
                                const std::vector<bool>& keyframe_had, const std::string& descriptor,
                                const std::string& line_descriptor);

}  // namespace mmvo
