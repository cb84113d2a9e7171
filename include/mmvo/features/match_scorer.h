// The match-scoring stage interface: scoring and filtering of keyframe -> frame matches before
// motion estimation. FEF² (SPEC §5, fef2/) implements it; the tracker chooses a scorer by name
// (tracking/scoring.h: `none` passes every match through with score 0, `fef2`).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mmvo/features/types.h"

namespace mmvo {

// The matches of one keyframe -> frame step, per feature set.
struct FrameMatches {
  std::vector<std::vector<FeatureMatch>> points;  // [s]: matches of FrameFeatures::points[s]
  std::vector<std::vector<FeatureMatch>> lines;   // [l]: matches of FrameFeatures::lines[l]
  int NumPoints() const { return Count(points); }
  int NumLines() const { return Count(lines); }

 private:
  static int Count(const std::vector<std::vector<FeatureMatch>>& sets) {
    int n = 0;
    for (const auto& m : sets) n += static_cast<int>(m.size());
    return n;
  }
};

// A point match of set `set` (index into FrameFeatures::points) with its score.
struct ScoredMatch {
  int set = 0;
  FeatureMatch match;
  double score = 0.0;
};

struct ScoringReport {
  int input_matches = 0;  // point matches in
  int rejected = 0;       // dropped as outliers by the scorer
  int selected = 0;       // handed to motion estimation
  int sample_first = 0;   // hypotheses should be drawn from the first this many (0: from all)
};

// Thread-safety: one instance per tracker; not re-entrant.
class MatchScorer {
 public:
  virtual ~MatchScorer() = default;
  virtual std::string Name() const = 0;
  // Returns the point matches to use for motion estimation, best first.
  virtual std::vector<ScoredMatch> Score(const FrameFeatures& source, const FrameFeatures& target,
                                         const FrameMatches& matches, ScoringReport* report) = 0;
};

}  // namespace mmvo
