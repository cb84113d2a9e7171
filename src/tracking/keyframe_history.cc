#include "tracking/keyframe_history.h"

#include <algorithm>

namespace mmvo {

KeyframeHistory::KeyframeHistory(const TrackerOptions& options)
    : options_(options), selector_(CreateKeyframeSelector(options.keyframe)) {}

std::shared_ptr<const Keyframe> KeyframeHistory::SetKeyframe(const KeyframeCandidate& c,
                                                             int correspondences_to_previous, int origin_id,
                                                             const Isometry3& T_output_origin) {
  std::shared_ptr<const Keyframe> previous = std::move(keyframe_);
  keyframe_ = MakeKeyframe(c, options_.matcher, options_.line_matcher);
  selector_->OnNewKeyframe(c.frame_index, correspondences_to_previous);
  candidates_.clear();
  log_index_[c.frame_index] = log_.size();
  log_.push_back({c.frame_index, c.timestamp_s, origin_id, T_output_origin * c.T_origin_cam});
  return previous;
}

std::optional<KeyframeHistory::Choice> KeyframeHistory::Select(const KeyframeObservation& obs,
                                                               const KeyframeCandidate& current) {
  const KeyframeDecision d = selector_->Observe(obs);
  if (d.keep_candidate && obs.can_anchor) {
    candidates_.push_back(current);
    while (static_cast<int>(candidates_.size()) > options_.keyframe.two_stage.max_candidates) candidates_.pop_front();
  }
  if (!d.new_keyframe) return std::nullopt;
  if (d.keyframe_frame_index == obs.frame_index) {
    if (!obs.can_anchor) return std::nullopt;  // too few depth-valid features: keep the old keyframe
    return Choice{d.keyframe_frame_index, true, {}, d.reason};
  }
  const auto it = std::find_if(candidates_.begin(), candidates_.end(),
                               [&](const KeyframeCandidate& c) { return c.frame_index == d.keyframe_frame_index; });
  if (it == candidates_.end()) return std::nullopt;
  return Choice{d.keyframe_frame_index, false, *it, d.reason};
}

void KeyframeHistory::Clear() {
  keyframe_.reset();
  candidates_.clear();
  last_tracked_.reset();
}

}  // namespace mmvo
