// Keyframe identification: decides, after each tracked frame, whether the matching source changes.
// Stage interface chosen by name (`tracker.keyframe_selector`); SPEC §7's two-stage selector plugs in
// here beside the simple rule of the ORB baseline.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mmvo/core/options.h"

namespace mmvo {

// What the selector sees of one frame tracked against the current keyframe.
struct KeyframeObservation {
  int frame_index = -1;
  int num_matches = 0;        // correspondences after matching
  int num_inliers = 0;        // PnP inliers ("stereo landmarks")
  int keyframe_features = 0;  // robust (depth-valid) features of the current keyframe
  bool tracked = false;       // the frame got a visual pose
  bool can_anchor = false;    // the frame has enough depth to become a keyframe
};

struct KeyframeDecision {
  bool keep_candidate = false;  // the tracker must keep this frame: it may become the keyframe later
  bool new_keyframe = false;
  int keyframe_frame_index = -1;  // which frame becomes the keyframe (the current or a kept candidate)
  std::string reason;
};

struct SimpleKeyframeOptions {
  int min_inliers = 100;          // new keyframe when inliers fall below this
  double min_inlier_ratio = 0.6;  // ... or below this share of the first frame's inliers on the keyframe
  int max_frames = 0;             // ... or after this many frames on one keyframe (0: never)

  void Visit(OptionVisitor& v);
  void Validate() const;
};

// SPEC §7 / thesis §4.6: a posteriori choice from a temporary collection of candidate frames.
struct TwoStageKeyframeOptions {
  double collect_ratio = 0.5;    // stage 1: inliers below this share of the keyframe's robust features ...
  int collect_after_frames = 5;  // ... for at least this many successive frames starts the collection
  int min_inliers = 100;         // stage 2: inliers below this absolute count, or below the median
                                 // correspondences between successive keyframes of the origin
  double window_share = 0.25;    // choose among the last share of the frames since the keyframe ...
  int window_min = 3;            // ... but at least this many
  int max_candidates = 30;       // memory bound of the collection (oldest dropped first)

  void Visit(OptionVisitor& v);
  void Validate() const;
};

struct KeyframeOptions {
  std::string selector = "simple";  // registry name: simple | two_stage
  SimpleKeyframeOptions simple;
  TwoStageKeyframeOptions two_stage;

  void Visit(OptionVisitor& v);
  void Validate() const;
};

// Thread-safety: one instance per tracker; not re-entrant.
class KeyframeSelector {
 public:
  virtual ~KeyframeSelector() = default;
  virtual std::string Name() const = 0;
  // Called when a new keyframe has been set. `correspondences_to_previous` is the number of
  // correspondences of that frame with the previous keyframe, or -1 when it starts a new origin
  // (the selector then forgets the origin's keyframe history too).
  virtual void OnNewKeyframe(int frame_index, int correspondences_to_previous) = 0;
  // Called once per frame tracked against the current keyframe.
  virtual KeyframeDecision Observe(const KeyframeObservation& observation) = 0;
};

std::vector<std::string> RegisteredKeyframeSelectors();
// Throws ConfigError listing the registered names for an unknown selector.
std::unique_ptr<KeyframeSelector> CreateKeyframeSelector(const KeyframeOptions& options);

}  // namespace mmvo
