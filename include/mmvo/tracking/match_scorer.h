// Scoring and filtering of keyframe -> frame matches before motion estimation. This is where FEF²
// (SPEC §5) plugs in; the `none` scorer passes every match through with score 0.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mmvo/config/options.h"
#include "mmvo/features/types.h"
#include "mmvo/fef2/fef2_options.h"

namespace mmvo {

// The matches of one keyframe -> frame step, per feature set.
struct FrameMatches {
  std::vector<std::vector<FeatureMatch>> points;  // [s]: matches of FrameFeatures::points[s]
  std::vector<std::vector<FeatureMatch>> lines;   // [l]: matches of FrameFeatures::lines[l]
  int NumPoints() const;
  int NumLines() const;
};

// A point match of set `set` (index into FrameFeatures::points) with its score.
struct ScoredMatch {
  int set = 0;
  FeatureMatch match;
  double score = 0.0;
};

struct ScoringReport {
  int input_matches = 0;   // point matches in
  int rejected = 0;        // dropped as outliers by the scorer
  int selected = 0;        // handed to motion estimation
  int sample_first = 0;    // hypotheses should be drawn from the first this many (0: from all)
};

// The `tracker.scoring` section.
struct ScoringOptions {
  std::string method = "none";  // scorer registry name: none | fef2 (when registered)
  Fef2Options fef2;             // section `fef2:`

  void Visit(OptionVisitor& v);
  void Validate() const;        // unknown method -> ConfigError listing the registered names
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

std::vector<std::string> RegisteredScorers();
// Throws ConfigError listing the registered names for an unknown method.
std::unique_ptr<MatchScorer> CreateScorer(const ScoringOptions& options);

}  // namespace mmvo
