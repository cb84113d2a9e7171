// Place recognition and relocalisation on a rendered walk that comes back over its start: keyframes
// of its first 10 s (at their true poses) against frames of 18-20 s. Measures recall — a keyframe
// of the same place (within 0.5 m and 30 degrees) among the most similar max_candidates — and how many
// queries relocalise, with what error; no query may relocalise to a wrong pose.
#include <gtest/gtest.h>

#include <cstdio>

#include "mmvo/features/extractor.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/reloc/relocalise.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "reloc/reloc_views.h"

namespace mmvo {
namespace {

using test::AngleDeg;

TEST(PlaceRecall, KeyframesOfTheStartFoundFromTheReturn) {
  SyntheticOptions o;
  o.frames = 600;
  SyntheticSequence seq(o);
  const PinholeCamera camera = seq.camera();
  FeatureExtractor extractor(LoadPipelineConfig("full_map").tracker.features);
  const RelocOptions options;
  const std::unique_ptr<PlaceDescriptor> place = CreatePlaceDescriptor(options.place);
  KeyframeDatabase db(options.max_memory_mb);
  std::vector<test::RelocView> queries;
  RgbdFrame f;
  while (seq.Next(&f).status == ReadStatus::kOk) {
    const bool keyframe = f.index <= 300 && f.index % 10 == 0;
    const bool query = f.index >= 540 && f.index % 3 == 0;
    if (!keyframe && !query) continue;
    test::RelocView v = test::MakeView(f, seq.GroundTruth()[f.index].T_world_cam, &extractor);
    if (query) {
      queries.push_back(std::move(v));
    } else {
      db.Add(test::EntryOf(v, *place, camera));
    }
  }
  ASSERT_EQ(db.size(), 31u);
  int with_place = 0, recalled = 0, relocalised = 0, wrong = 0;
  double worst_m = 0.0, sum_ms = 0.0;
  for (const test::RelocView& q : queries) {
    std::vector<int> relevant;
    for (const DatabaseKeyframe& e : db.entries()) {
      if ((e.T_origin_kf.translation() - q.T_world_cam.translation()).norm() < 0.5 &&
          AngleDeg(e.T_origin_kf, q.T_world_cam) < 30.0) {
        relevant.push_back(e.id);
      }
    }
    const RelocReport r =
        Relocalise(options, db, *place, {&q.features, &q.frame, place->Describe(q.frame.color), {}}, camera);
    sum_ms += r.ms;
    if (!relevant.empty()) {
      ++with_place;
      // Recall at the number of candidates verified: a keyframe of the place among the most similar.
      const auto sim = [&](const cv::Mat& a, const cv::Mat& b) { return place->Similarity(a, b); };
      bool found = false;
      for (const PlaceCandidate& c :
           db.Query(place->Describe(q.frame.color), {}, options.max_candidates, options.min_similarity, sim)) {
        found |= std::find(relevant.begin(), relevant.end(), db.entries()[c.index].id) != relevant.end();
      }
      recalled += found ? 1 : 0;
    }
    if (!r.success) continue;
    const double err = (r.T_origin_cam.translation() - q.T_world_cam.translation()).norm();
    worst_m = std::max(worst_m, err);
    if (err > 0.05 || AngleDeg(r.T_origin_cam, q.T_world_cam) > 2.0) ++wrong;
    ++relocalised;
  }
  std::printf(
      "%zu queries, %d with a keyframe of their place: recall@%d %d / %d; "
      "%d relocalised (worst position error %.4f m), %d wrong; %.2f ms per attempt\n",
      queries.size(), with_place, options.max_candidates, recalled, with_place, relocalised, worst_m, wrong,
      sum_ms / queries.size());
  ASSERT_GE(with_place, 10);
  EXPECT_GE(recalled, 0.6 * with_place);
  EXPECT_GE(relocalised, 0.8 * with_place);
  EXPECT_EQ(wrong, 0);
  EXPECT_LT(worst_m, 0.02);
}

}  // namespace
}  // namespace mmvo
