#include "mmvo/tracking/keyframe_selector.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <map>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {

void SimpleKeyframeOptions::Visit(OptionVisitor& v) {
  v.Field("min_inliers", &min_inliers, "new keyframe below this many inliers", Range::AtLeast(0));
  v.Field("min_inlier_ratio", &min_inlier_ratio, "share of the keyframe's first inlier count", Range::Fraction());
  v.Field("max_frames", &max_frames, "frames per keyframe before a forced change (0: never)", Range::AtLeast(0));
}

void SimpleKeyframeOptions::Validate() const {
  SimpleKeyframeOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.keyframe.simple");
}

namespace {

using Factory = std::function<std::unique_ptr<KeyframeSelector>(const KeyframeOptions&)>;

// The ORB baseline's rule: change keyframe when the inliers drop below an absolute count or below
// a share of what the keyframe started with. The current frame becomes the keyframe.
class SimpleKeyframeSelector final : public KeyframeSelector {
 public:
  explicit SimpleKeyframeSelector(const SimpleKeyframeOptions& o) : options_(o) {}
  std::string Name() const override { return "simple"; }
  void OnNewKeyframe(int frame_index, int correspondences_to_previous) override {
    reference_inliers_ = -1;
    frames_ = 0;
  }
  KeyframeDecision Observe(const KeyframeObservation& obs) override {
    KeyframeDecision d;
    if (!obs.tracked) return d;  // an untracked frame cannot anchor a keyframe
    ++frames_;
    if (reference_inliers_ < 0) reference_inliers_ = obs.num_inliers;
    if (obs.num_inliers < options_.min_inliers) {
      d.reason = "inliers " + std::to_string(obs.num_inliers) + " < " + std::to_string(options_.min_inliers);
    } else if (obs.num_inliers < options_.min_inlier_ratio * reference_inliers_) {
      d.reason = "inliers " + std::to_string(obs.num_inliers) + " < " + std::to_string(options_.min_inlier_ratio) +
                 " x " + std::to_string(reference_inliers_);
    } else if (options_.max_frames > 0 && frames_ >= options_.max_frames) {
      d.reason = "max_frames reached";
    } else {
      return d;
    }
    d.new_keyframe = true;
    d.keyframe_frame_index = obs.frame_index;
    return d;
  }

 private:
  SimpleKeyframeOptions options_;
  int reference_inliers_ = -1;
  int frames_ = 0;
};

// Thesis §4.6: stage 1 watches the inliers against the keyframe's robust features and, after
// `collect_after_frames` bad frames in a row, starts keeping candidate frames; stage 2 fires when
// the inliers fall below the origin's median keyframe-to-keyframe correspondences or the absolute
// minimum, and picks the best-rated (inliers / correspondences) candidate among the last
// `window_share` (>= window_min) of the frames since the keyframe.
class TwoStageKeyframeSelector final : public KeyframeSelector {
 public:
  explicit TwoStageKeyframeSelector(const TwoStageKeyframeOptions& o) : options_(o) {}
  std::string Name() const override { return "two_stage"; }

  void OnNewKeyframe(int frame_index, int correspondences_to_previous) override {
    if (correspondences_to_previous < 0) {
      keyframe_correspondences_.clear();
    } else {
      keyframe_correspondences_.push_back(correspondences_to_previous);
      // The median of a long origin moves slowly; a window keeps memory bounded.
      if (keyframe_correspondences_.size() > 200) keyframe_correspondences_.erase(keyframe_correspondences_.begin());
    }
    keyframe_index_ = frame_index;
    bad_streak_ = 0;
    collecting_ = false;
    candidates_.clear();
  }

  KeyframeDecision Observe(const KeyframeObservation& obs) override {
    KeyframeDecision d;
    if (!obs.tracked) {
      bad_streak_ = 0;  // "successive" frames: an untracked frame breaks the streak
      return d;
    }
    const bool weak = obs.num_inliers < options_.collect_ratio * obs.keyframe_features;
    bad_streak_ = weak ? bad_streak_ + 1 : 0;
    if (bad_streak_ >= options_.collect_after_frames) collecting_ = true;
    if (!collecting_) return d;

    if (obs.can_anchor) {
      const double rating = obs.num_matches > 0 ? double(obs.num_inliers) / obs.num_matches : 0.0;
      candidates_.push_back({obs.frame_index, rating});
      while (static_cast<int>(candidates_.size()) > options_.max_candidates) candidates_.pop_front();
      d.keep_candidate = true;
    }
    const double median = Median();
    const bool below_median = median > 0 && obs.num_inliers < median;
    const bool below_min = obs.num_inliers < options_.min_inliers;
    if (!below_median && !below_min) return d;

    // The window: the last window_share of the frames since the keyframe, at least window_min,
    // rounded down as in the thesis's example (keyframe 21 frames ago -> the last 5 frames).
    const int since = obs.frame_index - keyframe_index_;
    const int window =
        std::max(options_.window_min, static_cast<int>(std::floor(options_.window_share * since + 1e-9)));
    const int first = obs.frame_index - window + 1;
    const Candidate* best = nullptr;
    for (const auto& c : candidates_) {
      if (c.frame_index >= first && (!best || c.rating > best->rating)) best = &c;
    }
    if (!best) return d;  // nothing eligible yet (no depth in the window): keep collecting
    d.new_keyframe = true;
    d.keyframe_frame_index = best->frame_index;
    d.reason = std::string(below_min ? "inliers below the minimum" : "inliers below the keyframe median") +
               ", best of the last " + std::to_string(window) + " frames";
    return d;
  }

 private:
  struct Candidate {
    int frame_index;
    double rating;
  };
  double Median() const {
    if (keyframe_correspondences_.empty()) return 0.0;
    std::vector<int> v = keyframe_correspondences_;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    double m = v[v.size() / 2];
    if (v.size() % 2 == 0) {
      const int lower = *std::max_element(v.begin(), v.begin() + v.size() / 2);
      m = 0.5 * (m + lower);
    }
    return m;
  }

  TwoStageKeyframeOptions options_;
  std::vector<int> keyframe_correspondences_;  // per keyframe change in this origin (bounded below)
  int keyframe_index_ = 0;
  int bad_streak_ = 0;
  bool collecting_ = false;
  std::deque<Candidate> candidates_;
};

const std::map<std::string, Factory>& Registry() {
  static const std::map<std::string, Factory> registry{
      {"simple", [](const KeyframeOptions& o) { return std::make_unique<SimpleKeyframeSelector>(o.simple); }},
      {"two_stage", [](const KeyframeOptions& o) { return std::make_unique<TwoStageKeyframeSelector>(o.two_stage); }},
  };
  return registry;
}

std::string Names() {
  std::string out;
  for (const auto& kv : Registry()) out += (out.empty() ? "" : ", ") + kv.first;
  return out;
}

}  // namespace

void TwoStageKeyframeOptions::Visit(OptionVisitor& v) {
  v.Field("collect_ratio", &collect_ratio, "stage 1: share of the keyframe's robust features", Range::Fraction());
  v.Field("collect_after_frames", &collect_after_frames, "stage 1: successive weak frames", Range::AtLeast(1));
  v.Field("min_inliers", &min_inliers, "stage 2: absolute inlier minimum", Range::AtLeast(0));
  v.Field("window_share", &window_share, "share of frames since the keyframe to choose from", Range::Fraction());
  v.Field("window_min", &window_min, "minimum frames to choose from", Range::AtLeast(1));
  v.Field("max_candidates", &max_candidates, "candidate frames kept at most", Range::AtLeast(1));
}

void TwoStageKeyframeOptions::Validate() const {
  TwoStageKeyframeOptions copy = *this;
  CheckRanges(VisitOf(&copy), "tracker.keyframe.two_stage");
}

void KeyframeOptions::Visit(OptionVisitor& v) {
  v.Field("selector", &selector, "keyframe selector name");
  v.Nested("simple", &simple);
  v.Nested("two_stage", &two_stage);
}

void KeyframeOptions::Validate() const {
  if (!Registry().count(selector)) {
    throw ConfigError("tracker.keyframe.selector: unknown selector '" + selector + "'; registered: " + Names());
  }
  simple.Validate();
  two_stage.Validate();
}

std::vector<std::string> RegisteredKeyframeSelectors() {
  std::vector<std::string> out;
  for (const auto& kv : Registry()) out.push_back(kv.first);
  return out;
}

std::unique_ptr<KeyframeSelector> CreateKeyframeSelector(const KeyframeOptions& options) {
  const auto it = Registry().find(options.selector);
  if (it == Registry().end()) {
    throw ConfigError("tracker.keyframe.selector: unknown selector '" + options.selector + "'; registered: " + Names());
  }
  return it->second(options);
}

}  // namespace mmvo
