// Internal: the tracker's relocalisation stage (tracker.reloc) — a frame that could not be tracked
// located against the keyframe database of its origin (reloc/relocalise.h), and what a keyframe
// leaves in that database.
#pragma once

#include <opencv2/core.hpp>
#include <optional>

#include "mmvo/core/frame.h"
#include "mmvo/reloc/keyframe_database.h"
#include "mmvo/reloc/relocalise.h"
#include "mmvo/tracking/frame_processor.h"
#include "tracking/keyframe.h"

namespace mmvo {

struct TrackerState;

// The database's entry of a keyframe: its place descriptor and depth-valid point features.
DatabaseKeyframe DatabaseKeyframeOf(const KeyframeCandidate& c, int origin);

// Whether a frame in `state` after frame -> keyframe tracking is one to relocalise: relocalisation
// is on, the frame has an origin and no visual pose, and it is lost (or only predicted, with
// reloc.while_predicted).
bool WantsRelocalisation(const TrackerState& s, TrackingState state);

// The attempt against the current origin's keyframes (counts and time into `r`); `predicted`: the
// frame's predicted pose when it has one (not lost). On success the tracker drops its keyframe (the
// frame becomes the keyframe: Resume), and its motion history and IMU state too unless the found
// pose is within 10 cm and 10 degrees of the prediction (a short failure, not a jump); on failure of
// a lost frame reloc.max_wait_s after the loss, the origin is reset (a new one starts).
RelocReport RelocaliseFrame(TrackerState* s, const RgbdFrame& frame, const FrameFeatures& features,
                            const cv::Mat& place, const std::optional<Isometry3>& predicted, FrameResult* r);

// Whether this frame looks for an older origin: relocalisation on, the frame a new keyframe with a
// visual pose (`state`) in an origin that is not the run's first and has no link yet.
bool WantsOriginLink(const TrackerState& s, const FrameResult& r, TrackingState state);

// The new keyframe (this frame, at T_origin_cam in the current origin) relocalised against the
// older origins' keyframes; on success the link into r->link (time into stage "reloc").
void LinkOrigin(TrackerState* s, const RgbdFrame& frame, const cv::Mat& place, const Isometry3& T_origin_cam,
                FrameResult* r);

}  // namespace mmvo
