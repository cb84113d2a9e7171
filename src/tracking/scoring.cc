#include "mmvo/tracking/scoring.h"

#include <functional>
#include <map>

#include "mmvo/core/error.h"
#include "mmvo/fef2/fef2_scorer.h"

namespace mmvo {

namespace {

// Passes every point match through, in set order: the MF configuration (no FEF²).
class NoScorer final : public MatchScorer {
 public:
  std::string Name() const override { return "none"; }
  std::vector<ScoredMatch> Score(const FrameFeatures&, const FrameFeatures&, const FrameMatches& matches,
                                 ScoringReport* report) override {
    std::vector<ScoredMatch> out;
    for (size_t s = 0; s < matches.points.size(); ++s) {
      for (const auto& m : matches.points[s]) out.push_back({static_cast<int>(s), m, 0.0});
    }
    *report = ScoringReport{static_cast<int>(out.size()), 0, static_cast<int>(out.size())};
    return out;
  }
};

using Factory = std::function<std::unique_ptr<MatchScorer>(const ScoringOptions&, int width_px, int height_px)>;

// The registered scorers.
const std::map<std::string, Factory>& Registry() {
  static const std::map<std::string, Factory> registry{
      {"none", [](const ScoringOptions&, int, int) { return std::make_unique<NoScorer>(); }},
      {"fef2", [](const ScoringOptions& o, int w, int h) { return std::make_unique<Fef2Scorer>(o.fef2, w, h); }},
  };
  return registry;
}

std::string Names() {
  std::string names;
  for (const auto& kv : Registry()) names += (names.empty() ? "" : ", ") + kv.first;
  return names;
}

}  // namespace

void ScoringOptions::Visit(OptionVisitor& v) {
  v.Field("method", &method, "match scorer name");
  v.Nested("fef2", &fef2);
}

void ScoringOptions::Validate() const {
  if (!Registry().count(method)) {
    throw ConfigError("tracker.scoring.method: unknown scorer '" + method + "'; registered: " + Names());
  }
  fef2.Validate();
}

std::vector<std::string> RegisteredScorers() {
  std::vector<std::string> out;
  for (const auto& kv : Registry()) out.push_back(kv.first);
  return out;
}

std::unique_ptr<MatchScorer> CreateScorer(const ScoringOptions& options, int image_width_px, int image_height_px) {
  options.Validate();
  return Registry().at(options.method)(options, image_width_px, image_height_px);
}

}  // namespace mmvo
