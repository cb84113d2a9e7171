// Internal: map reuse (tracker.map.reuse, see map_options.h) — the older keyframe of the current
// origin that sees a new keyframe's place, found in the keyframe database by place similarity among
// the keyframes no longer in the local map, verified as a relocalisation is (descriptor matches,
// PnP-RANSAC, the depth check), and rebuilt from its database entry as an anchor for the map.
#pragma once

#include <optional>

#include "mmvo/core/frame.h"
#include "mmvo/map/local_map.h"
#include "tracking/keyframe.h"

namespace mmvo {

struct TrackerState;

// The anchor for candidate `c` (about to become a keyframe; `frame` is its frame, for the depth
// check), or none: reuse off, no candidate, none verified, or the verified pose further from the
// candidate's than the max_correction bounds allow.
std::optional<AnchorKeyframe> FindAnchor(const TrackerState& s, const KeyframeCandidate& c, const RgbdFrame& frame);

}  // namespace mmvo
