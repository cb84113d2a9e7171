// Place recognition and relocalisation on the recorded TUM clips (../shared/data; skipped without):
// keyframes every 5th frame of the first 100 at their ground-truth poses, the frames 100-199 (the
// camera goes back over the same ground) as queries. Prints recall@4 (a keyframe within 0.3 m and
// 20 degrees among the most similar) and how many queries relocalise, with what error.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/test_support.h"
#include "mmvo/eval/association.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/io/dataset.h"
#include "mmvo/pipeline/camera_selection.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/reloc/relocalise.h"
#include "reloc/reloc_views.h"

namespace mmvo {
namespace {

struct Recall {
  int with_place = 0, recalled = 0, relocalised = 0, within_3cm = 0, queries = 0;
  double worst_m = 0.0;
};

Recall RunClip(const std::string& folder) {
  Recall out;
  const std::string dir = test::SharedDataDir() + "/" + folder;
  const PipelineConfig config = LoadPipelineConfig("full_map");
  const PinholeCamera camera = LoadCamera(ResolveCameraFile(dir, "", nullptr));
  auto reader = OpenSequence(dir, config.dataset, camera.depth_scale());
  const Trajectory& gt = reader->GroundTruth();
  const std::vector<StampMatch> m = AssociateStamps(reader->FrameTimestamps(), TrajectoryStamps(gt), 0.02);
  std::map<int, Isometry3> truth;
  for (const StampMatch& s : m) truth[s.a] = gt[s.b].T_world_cam;
  FeatureExtractor extractor(config.tracker.features);
  const RelocOptions options;
  const std::unique_ptr<PlaceDescriptor> place = CreatePlaceDescriptor(options.place);
  KeyframeDatabase db(options.max_memory_mb);
  std::vector<test::RelocView> queries;
  RgbdFrame f;
  while (reader->Next(&f).status == ReadStatus::kOk && f.index < 200) {
    if (!truth.count(f.index)) continue;
    if (f.index < 100 && f.index % 5 == 0) {
      db.Add(test::EntryOf(test::MakeView(f, truth[f.index], &extractor), *place, camera));
    } else if (f.index >= 100 && f.index % 5 == 0) {
      queries.push_back(test::MakeView(f, truth[f.index], &extractor));
    }
  }
  const auto sim = [&](const cv::Mat& a, const cv::Mat& b) { return place->Similarity(a, b); };
  for (const test::RelocView& q : queries) {
    ++out.queries;
    std::vector<int> relevant;
    for (const DatabaseKeyframe& e : db.entries()) {
      if ((e.T_origin_kf.translation() - q.T_world_cam.translation()).norm() < 0.3 &&
          test::AngleDeg(e.T_origin_kf, q.T_world_cam) < 20.0) {
        relevant.push_back(e.id);
      }
    }
    const cv::Mat p = place->Describe(q.frame.color);
    if (!relevant.empty()) {
      ++out.with_place;
      bool found = false;
      for (const PlaceCandidate& c : db.Query(p, {}, options.max_candidates, options.min_similarity, sim)) {
        found |= std::find(relevant.begin(), relevant.end(), db.entries()[c.index].id) != relevant.end();
      }
      out.recalled += found ? 1 : 0;
    }
    const RelocReport r = Relocalise(options, db, *place, {&q.features, &q.frame, p, {}}, camera);
    if (!r.success) continue;
    ++out.relocalised;
    const double err = (r.T_origin_cam.translation() - q.T_world_cam.translation()).norm();
    out.worst_m = std::max(out.worst_m, err);
    out.within_3cm += err < 0.03 ? 1 : 0;
  }
  std::printf(
      "%s: %d queries, %d with a keyframe of their place, recall@%d %d; %d relocalised, %d of them within "
      "3 cm of the ground truth (worst %.3f m)\n",
      folder.c_str(), out.queries, out.with_place, options.max_candidates, out.recalled, out.relocalised,
      out.within_3cm, out.worst_m);
  return out;
}

TEST(PlaceRecallReal, Fr1Clips) {
  if (test::SharedDataDir().empty()) GTEST_SKIP() << "../shared/data not found";
  for (const char* clip : {"tum_fr1_xyz_head", "tum_fr1_rpy_head"}) {
    const Recall r = RunClip(clip);
    ASSERT_GE(r.queries, 15) << clip;
    // Measured: fr1/xyz 20 of 20 queries with a keyframe of their place, recall@4 20, 17 relocalised,
    // all within 3 cm (worst 0.023 m); fr1/rpy 15, recall@4 14, 13 relocalised, 6 within 3 cm (worst
    // 0.055 m: fast turns, the rolling shutter uncompensated without a motion prior). No query may
    // relocalise 10 cm off (a false relocalisation).
    EXPECT_GE(r.relocalised, r.with_place / 2) << clip;
    EXPECT_GE(r.recalled, (2 * r.with_place) / 3) << clip;
    EXPECT_LT(r.worst_m, 0.1) << clip;
  }
}

}  // namespace
}  // namespace mmvo
