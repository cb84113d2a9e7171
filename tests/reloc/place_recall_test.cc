// Place recognition and relocalisation on a rendered walk that comes back over its start: keyframes
// of its first 10 s (at their true poses) against frames of 18-20 s. Measures recall — a keyframe
// of the same place (within 0.5 m and 30 degrees) among the most similar max_candidates — and how many
// queries relocalise, with what error; no query may relocalise to a wrong pose.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "mmvo/features/extractor.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/reloc/relocalise.h"
#include "mmvo/synth/synthetic_sequence.h"

namespace mmvo {
namespace {

struct View {
  RgbdFrame frame;
  Isometry3 T_world_cam;
  FrameFeatures features;
};

double AngleDeg(const Isometry3& a, const Isometry3& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * 180.0 / M_PI;
}

TEST(PlaceRecall, KeyframesOfTheStartFoundFromTheReturn) {
  SyntheticOptions o;
  o.frames = 600;
  SyntheticSequence seq(o);
  const PinholeCamera camera = seq.camera();
  FeatureExtractor extractor(LoadPipelineConfig("full_map").tracker.features);
  const RelocOptions options;
  const std::unique_ptr<PlaceDescriptor> place = CreatePlaceDescriptor(options.place);
  KeyframeDatabase db(options.max_memory_mb);
  std::vector<View> queries;
  RgbdFrame f;
  while (seq.Next(&f).status == ReadStatus::kOk) {
    const bool keyframe = f.index <= 300 && f.index % 10 == 0;
    const bool query = f.index >= 540 && f.index % 3 == 0;
    if (!keyframe && !query) continue;
    View v;
    v.frame = f;
    v.frame.color = f.color.clone();
    v.frame.depth_raw = f.depth_raw.clone();
    v.T_world_cam = seq.GroundTruth()[f.index].T_world_cam;
    cv::Mat gray;
    cv::cvtColor(f.color, gray, cv::COLOR_BGR2GRAY);
    v.features = extractor.Extract(gray);
    if (query) {
      queries.push_back(std::move(v));
      continue;
    }
    DatabaseKeyframe e;
    e.id = f.index;
    e.origin = 0;
    e.T_origin_kf = v.T_world_cam;
    e.place = place->Describe(f.color);
    std::vector<cv::Mat> rows;
    for (const PointFeatures& set : v.features.points) {
      for (size_t i = 0; i < set.keypoints.size(); ++i) {
        const cv::Point2f& p = set.keypoints[i].pt;
        const double d = f.DepthAt(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
        if (d <= 0.0) continue;
        rows.push_back(set.descriptors.row(static_cast<int>(i)));
        e.points_kf.push_back(camera.BackProject(Vec2(p.x, p.y), d));
        e.octaves.push_back(set.keypoints[i].octave);
      }
    }
    cv::vconcat(rows, e.descriptors);
    db.Add(std::move(e));
  }
  ASSERT_EQ(db.size(), 31u);
  int with_place = 0, recalled = 0, relocalised = 0, wrong = 0;
  double worst_m = 0.0, sum_ms = 0.0;
  for (const View& q : queries) {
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
