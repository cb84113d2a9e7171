// Internal: the tracker's keyframes — the current one (the matching source), the candidates the
// selector may still choose (SPEC §7's a-posteriori choice), the newest tracked frame that could
// anchor one, and the log of every keyframe of the run with its latest pose.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "mmvo/tracking/frame_processor.h"
#include "mmvo/tracking/keyframe_selector.h"
#include "mmvo/tracking/tracker_options.h"
#include "tracking/keyframe.h"

namespace mmvo {

class KeyframeHistory {
 public:
  explicit KeyframeHistory(const TrackerOptions& options);

  const std::shared_ptr<const Keyframe>& keyframe() const { return keyframe_; }
  const std::optional<KeyframeCandidate>& last_tracked() const { return last_tracked_; }
  const std::vector<KeyframePose>& log() const { return log_; }

  // Makes the candidate the keyframe (`correspondences_to_previous` = -1: it anchors a new
  // origin), logged in `origin_id` at its output pose T_output_origin * T_origin_cam. Returns the
  // keyframe it replaces (null for an origin's first).
  std::shared_ptr<const Keyframe> SetKeyframe(const KeyframeCandidate& c, int correspondences_to_previous,
                                              int origin_id, const Isometry3& T_output_origin);
  // The selector's verdict on a frame tracked against the keyframe (`current`: its candidate,
  // `can_anchor`: it has depth enough to become a keyframe): which frame becomes the keyframe now,
  // if one does — the current one, or an earlier kept candidate (then in `earlier`). Keeps
  // `current` when the selector wants it kept.
  struct Choice {
    int frame_index = -1;
    bool is_current = false;
    KeyframeCandidate earlier;  // the chosen candidate unless is_current
    std::string reason;
  };
  std::optional<Choice> Select(const KeyframeObservation& observation, const KeyframeCandidate& current);
  // The newest tracked frame that can anchor a keyframe (retried against when tracking fails).
  void SetLastTracked(const KeyframeCandidate& c) { last_tracked_ = c; }
  // A new origin: no keyframe, candidate or tracked frame (the log stays).
  void Clear();

  // A bundle adjustment moved keyframes (`corrections`, T_new_old): the log takes the map's poses
  // (`pose_of`: the map's current pose of a keyframe, false when it has none) in the output frame;
  // when the current keyframe moved, the candidates and the last tracked frame move with it and
  // its correction is returned.
  template <class PoseOf>
  std::optional<Isometry3> ApplyCorrections(const std::map<int, Isometry3>& corrections, const PoseOf& pose_of,
                                            const Isometry3& T_output_origin);

 private:
  TrackerOptions options_;
  std::unique_ptr<KeyframeSelector> selector_;
  std::shared_ptr<const Keyframe> keyframe_;
  std::deque<KeyframeCandidate> candidates_;       // frames the selector may still choose
  std::optional<KeyframeCandidate> last_tracked_;  // newest frame with a visual pose that can anchor
  std::vector<KeyframePose> log_;                  // every keyframe of the run, latest poses
  std::map<int, size_t> log_index_;                // frame index -> log_ entry
};

template <class PoseOf>
std::optional<Isometry3> KeyframeHistory::ApplyCorrections(const std::map<int, Isometry3>& corrections,
                                                           const PoseOf& pose_of, const Isometry3& T_output_origin) {
  for (const auto& [id, delta] : corrections) {
    const auto it = log_index_.find(id);
    if (it == log_index_.end()) continue;
    Isometry3& T = log_[it->second].T_origin_kf;
    if (pose_of(id, &T)) T = T_output_origin * T;
  }
  if (!keyframe_) return std::nullopt;
  // Poses tracked against the keyframe move with it.
  const auto it = corrections.find(keyframe_->frame_index);
  if (it == corrections.end()) return std::nullopt;
  const Isometry3& delta = it->second;
  for (KeyframeCandidate& c : candidates_) c.T_origin_cam = delta * c.T_origin_cam;
  if (last_tracked_) last_tracked_->T_origin_cam = delta * last_tracked_->T_origin_cam;
  return delta;
}

}  // namespace mmvo
