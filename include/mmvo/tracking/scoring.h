// The match scorer the tracker runs (`tracker.scoring`), chosen by name from the registered ones:
// `none` (every match, in set order, score 0: the MF configuration) and `fef2` (fef2/fef2_scorer.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mmvo/core/options.h"
#include "mmvo/features/match_scorer.h"
#include "mmvo/fef2/fef2_options.h"

namespace mmvo {

// The `tracker.scoring` section.
struct ScoringOptions {
  std::string method = "none";  // scorer registry name: none | fef2
  Fef2Options fef2;             // section `fef2:`

  void Visit(OptionVisitor& v);
  void Validate() const;  // unknown method -> ConfigError listing the registered names
};

std::vector<std::string> RegisteredScorers();
// A scorer for images of `image_width_px` x `image_height_px` (FEF²'s cells need the size, which
// features do not carry). Throws ConfigError listing the registered names for an unknown method.
std::unique_ptr<MatchScorer> CreateScorer(const ScoringOptions& options, int image_width_px, int image_height_px);

}  // namespace mmvo
