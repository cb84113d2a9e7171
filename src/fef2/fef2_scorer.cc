#include "mmvo/fef2/fef2_scorer.h"

#include <algorithm>
#include <cmath>

#include "mmvo/core/error.h"
#include "mmvo/fef2/iacc.h"
#include "mmvo/fef2/ircc.h"

namespace mmvo {

int KeepCount(int n, const Fef2Options& options) {
  const int share = static_cast<int>(std::ceil(options.keep_share * n - 1e-9));
  return std::min(n, std::max(share, options.keep_min));
}

std::vector<ScoredMatch> SelectBest(std::vector<ScoredMatch> scored, const Fef2Options& options) {
  std::stable_sort(scored.begin(), scored.end(),
                   [](const ScoredMatch& a, const ScoredMatch& b) { return a.score > b.score; });
  scored.resize(KeepCount(static_cast<int>(scored.size()), options));
  return scored;
}

Fef2Scorer::Fef2Scorer(const Fef2Options& options, int image_width_px, int image_height_px)
    : options_(options), width_px_(image_width_px), height_px_(image_height_px) {
  options_.ValidateFor(width_px_, height_px_);
}

std::vector<ScoredMatch> Fef2Scorer::Score(const FrameFeatures& source, const FrameFeatures& target,
                                           const FrameMatches& matches, ScoringReport* report) {
  details_ = Fef2Details{};
  const int w = width_px_, h = height_px_;
  const bool by_target = options_.rank_by == "target";
  const std::vector<std::vector<double>> iacc = ComputeIaccScores(by_target ? target : source, w, h, options_);

  std::vector<std::vector<IrccVerdict>> verdicts;
  if (options_.use_line_clusters && source.NumLines() > 0 && target.NumLines() > 0) {
    const LineClusters sc = BuildLineClusters(source, options_);
    const LineClusters tc = BuildLineClusters(target, options_);
    const std::vector<int> correspondence = CorrespondClusters(sc, tc, matches, options_);
    verdicts = JudgeMatches(sc, tc, correspondence, matches);
    details_.source_clusters = static_cast<int>(sc.clusters.size());
    details_.target_clusters = static_cast<int>(tc.clusters.size());
    details_.corresponding_clusters =
        static_cast<int>(std::count_if(correspondence.begin(), correspondence.end(), [](int t) { return t >= 0; }));
  }

  ScoringReport r;
  std::vector<ScoredMatch> kept;
  kept.reserve(matches.NumPoints());
  for (size_t s = 0; s < matches.points.size(); ++s) {
    if (s >= iacc.size()) {
      throw InvalidInput("FEF²: matches for point set " + std::to_string(s) + " but the frame has " +
                         std::to_string(iacc.size()) + " point sets");
    }
    for (size_t k = 0; k < matches.points[s].size(); ++k) {
      const FeatureMatch& m = matches.points[s][k];
      const int feature = by_target ? m.target : m.source;
      if (feature < 0 || feature >= static_cast<int>(iacc[s].size())) {
        throw InvalidInput("FEF²: point set " + std::to_string(s) + " match " + std::to_string(m.source) + " -> " +
                           std::to_string(m.target) + " outside the features");
      }
      ++r.input_matches;
      const double s_iacc = iacc[s][feature];
      const IrccVerdict v = verdicts.empty() ? IrccVerdict::kNoVerdict : verdicts[s][k];
      if (v == IrccVerdict::kDisagree) {  // an outlier by its cluster: dropped (thesis §4.4.2)
        ++r.rejected;
        continue;
      }
      if (v == IrccVerdict::kAgree)
        ++details_.agreed;
      else
        ++details_.unjudged;
      kept.push_back({static_cast<int>(s), m, s_iacc + IrccScore(v, s_iacc, options_)});
    }
  }
  std::vector<ScoredMatch> out;
  if (options_.selection == "sampling") {
    r.sample_first = KeepCount(static_cast<int>(kept.size()), options_);
    Fef2Options all = options_;
    all.keep_share = 1.0;
    out = SelectBest(std::move(kept), all);  // sorted best first, none dropped
  } else {
    out = SelectBest(std::move(kept), options_);
  }
  r.selected = static_cast<int>(out.size());
  if (report) *report = r;
  return out;
}

}  // namespace mmvo
