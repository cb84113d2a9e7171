// FEF² as a MatchScorer (registered as "fef2"): S_f = S_f,IACC + S_f,IRCC (Eq. 4.2), outlier
// rejection by line clusters, and the selection of the best-scored matches for motion estimation.
#pragma once

#include <string>
#include <vector>

#include "mmvo/features/match_scorer.h"
#include "mmvo/features/types.h"
#include "mmvo/fef2/fef2_options.h"

namespace mmvo {

// How many of `n` surviving matches go to motion estimation: the best keep_share (rounded up),
// but at least keep_min, and never more than n.
int KeepCount(int n, const Fef2Options& options);

// Sorts by score, best first (equal scores keep their order), and keeps KeepCount of them.
std::vector<ScoredMatch> SelectBest(std::vector<ScoredMatch> scored, const Fef2Options& options);

// What one Score() call found, beyond ScoringReport (for tests and diagnostics).
struct Fef2Details {
  int source_clusters = 0;
  int target_clusters = 0;
  int corresponding_clusters = 0;  // source clusters with a target correspondence
  int agreed = 0;                  // matches confirmed by their cluster (S_IRCC = +S_IACC)
  int unjudged = 0;                // matches outside every corresponding cluster
};

// Runs IACC on both frames, IRCC when both frames have lines and use_line_clusters is set, drops
// the IRCC outliers and selects. A match's S_f uses the IACC score of the feature named by
// options.rank_by; the default is the target (current frame): the keyframe's scores stay the same
// for the whole life of the keyframe, while the current frame's reflect its own conditions (blur,
// lighting), which is what the ranking should react to. IRCC's magnitude is the same S_IACC.
// Unknown point detector names throw ConfigError (see DetectorWeight). Thread-safety as
// MatchScorer: one instance per tracker; last_details() is overwritten by every Score().
class Fef2Scorer final : public MatchScorer {
 public:
  // Scores features of images of image_width_px x image_height_px; validates.
  Fef2Scorer(const Fef2Options& options, int image_width_px, int image_height_px);
  std::string Name() const override { return "fef2"; }
  std::vector<ScoredMatch> Score(const FrameFeatures& source, const FrameFeatures& target, const FrameMatches& matches,
                                 ScoringReport* report) override;
  const Fef2Details& last_details() const { return details_; }

 private:
  Fef2Options options_;
  int width_px_ = 0, height_px_ = 0;
  Fef2Details details_;
};

}  // namespace mmvo
