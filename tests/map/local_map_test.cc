// The local map's bookkeeping on exact synthetic views: landmark creation from depth, association
// from tracking matches, fusion of duplicates, covisibility, culling and the keyframe bound.
#include "mmvo/map/local_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "map/map_scenes.h"
#include "mmvo/core/error.h"
#include "mmvo/map/projection_search.h"
#include "mmvo/map/window_ba.h"

namespace mmvo {
namespace {

using test::AsKeyframe;
using test::MakePointScene;
using test::MakeView;
using test::Translation;
using test::View;

MapOptions Options() {
  MapOptions o;
  o.enabled = true;
  return o;
}

// scene point -> landmark id, from what keyframe `id` observes.
std::map<int, int> LandmarkOfPoint(const LocalMap& map, int id, const View& v) {
  std::map<int, int> out;
  const MapKeyframe* kf = map.FindKeyframe(id);
  for (size_t i = 0; i < v.point_of.size(); ++i) {
    if (kf->landmark_ids[0][i] >= 0) out[v.point_of[i]] = kf->landmark_ids[0][i];
  }
  return out;
}

// Matches of view `v`'s features to the landmarks of the points in `known` (every `step`-th).
std::vector<LandmarkMatch> MatchesFor(const View& v, const std::map<int, int>& known, int step = 1) {
  std::vector<LandmarkMatch> out;
  for (size_t i = 0; i < v.point_of.size(); i += step) {
    const auto it = known.find(v.point_of[i]);
    if (it != known.end()) out.push_back({it->second, {0, static_cast<int>(i)}, 0});
  }
  return out;
}

bool Sees(const View& v, int point) {
  return std::find(v.point_of.begin(), v.point_of.end(), point) != v.point_of.end();
}

TEST(LocalMap, CreatesALandmarkPerDepthValidFeature) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(300);
  View v = MakeView(scene, Isometry3::Identity(), camera, 1);
  const int n = static_cast<int>(v.point_of.size());
  ASSERT_GT(n, 200);
  for (int i = 0; i < 10; ++i) v.points_cam[0][i] = Vec3::Zero();  // no depth there
  LocalMap map(Options(), camera, PyramidScale{});
  const KeyframeInsertionReport r = map.AddKeyframe(AsKeyframe(v, 0));
  EXPECT_EQ(r.created, n - 10);
  EXPECT_EQ(r.associated, 0);
  EXPECT_EQ(static_cast<int>(map.landmarks().size()), n - 10);
  for (const auto& [id, lm] : map.landmarks()) {
    ASSERT_EQ(lm.observations.size(), 1u);
    const int feature = lm.observations[0].feature.feature;
    EXPECT_GE(feature, 10);
    EXPECT_LT((lm.p_origin - scene.points[v.point_of[feature]]).norm(), 1e-9);
    EXPECT_EQ(lm.created_keyframe, 0);
    EXPECT_EQ(DescriptorDistance(lm.descriptor, v.features.points[0].descriptors.row(feature)), 0);
    EXPECT_GT(lm.max_distance_m, lm.min_distance_m);
  }
  EXPECT_EQ(map.FindKeyframe(0)->NumLandmarks(), n - 10);
}

TEST(LocalMap, MapsOnlyTheConfiguredDetectors) {
  const auto camera = test::SceneCamera();
  const View v = MakeView(MakePointScene(100), Isometry3::Identity(), camera, 1);  // one "orb" set
  MapOptions o = Options();
  o.detectors = {"gftt"};
  LocalMap map(o, camera, PyramidScale{});
  EXPECT_EQ(map.AddKeyframe(AsKeyframe(v, 0)).created, 0);
  o.detectors = {"orb"};
  LocalMap orb(o, camera, PyramidScale{});
  EXPECT_EQ(orb.AddKeyframe(AsKeyframe(v, 0)).created, static_cast<int>(v.point_of.size()));
}

TEST(LocalMap, AssociatesTrackingMatchesAndFusesTheDuplicates) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(300);
  const View v0 = MakeView(scene, Isometry3::Identity(), camera, 1);
  const View v1 = MakeView(scene, Translation(0.15, 0.0, 0.05), camera, 2);
  LocalMap map(Options(), camera, PyramidScale{});
  map.AddKeyframe(AsKeyframe(v0, 0));
  const std::map<int, int> known = LandmarkOfPoint(map, 0, v0);
  // Tracking found every other landmark; the rest of v1's features start as new landmarks,
  // which fusion recognises as duplicates of keyframe 0's.
  const std::vector<LandmarkMatch> matches = MatchesFor(v1, known, 2);
  const KeyframeInsertionReport r = map.AddKeyframe(AsKeyframe(v1, 1, matches));
  EXPECT_EQ(r.associated, static_cast<int>(matches.size()));
  int both = 0;
  for (const int p : v1.point_of) both += known.count(p) ? 1 : 0;
  EXPECT_GE(r.fused, (both - r.associated) * 9 / 10) << "most duplicates fused";
  // One landmark per scene point, seen by both keyframes where both see the point.
  const std::map<int, int> in1 = LandmarkOfPoint(map, 1, v1);
  int shared = 0;
  for (const auto& [point, id] : in1) {
    const Landmark* lm = map.FindLandmark(id);
    ASSERT_NE(lm, nullptr);
    EXPECT_LT((lm->p_origin - scene.points[point]).norm(), 1e-9);
    if (lm->observations.size() == 2) ++shared;
  }
  EXPECT_GE(shared, both * 9 / 10);
  const auto covisible = map.Covisibility(1);
  ASSERT_EQ(covisible.size(), 1u);
  EXPECT_EQ(covisible[0].first, 0);
  EXPECT_EQ(covisible[0].second, shared);
  EXPECT_EQ(map.LocalKeyframes(1), (std::vector<int>{1, 0}));
}

TEST(LocalMap, CullsLandmarksNoLaterKeyframeObserved) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(300);
  std::vector<char> hidden(300, 0);
  for (int i = 0; i < 50; ++i) hidden[i] = 1;  // seen by keyframe 0 only
  const View v0 = MakeView(scene, Isometry3::Identity(), camera, 1);
  const View v1 = MakeView(scene, Translation(0.05, 0.0, 0.0), camera, 2, hidden);
  const View v2 = MakeView(scene, Translation(0.10, 0.0, 0.0), camera, 3, hidden);
  LocalMap map(Options(), camera, PyramidScale{});
  map.AddKeyframe(AsKeyframe(v0, 0));
  const std::map<int, int> known = LandmarkOfPoint(map, 0, v0);
  map.AddKeyframe(AsKeyframe(v1, 1, MatchesFor(v1, known)));
  for (int i = 0; i < 50; ++i) {
    if (known.count(i)) {
      EXPECT_NE(map.FindLandmark(known.at(i)), nullptr) << "one keyframe later it stays";
    }
  }
  const KeyframeInsertionReport r = map.AddKeyframe(AsKeyframe(v2, 2, MatchesFor(v2, known)));
  int culled = 0;
  for (const auto& [point, id] : known) {
    const bool gone = map.FindLandmark(id) == nullptr;
    EXPECT_EQ(gone, !Sees(v1, point) && !Sees(v2, point)) << "point " << point;
    EXPECT_TRUE(point >= 50 || gone) << "point " << point;
    culled += gone ? 1 : 0;
  }
  EXPECT_EQ(r.culled, culled);
}

TEST(LocalMap, CullsLandmarksRarelyFoundWhereVisible) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(100);
  const View v0 = MakeView(scene, Isometry3::Identity(), camera, 1);
  const View v1 = MakeView(scene, Translation(0.05, 0.0, 0.0), camera, 2);
  LocalMap map(Options(), camera, PyramidScale{});
  map.AddKeyframe(AsKeyframe(v0, 0));
  const std::map<int, int> known = LandmarkOfPoint(map, 0, v0);
  const int poor = known.begin()->second, good = std::next(known.begin())->second;
  for (int k = 0; k < 4; ++k) map.MarkVisible({poor, good});  // 1 found of 5 visible: 0.2 < 0.25
  map.MarkFound({{good, {0, 1}, 0}, {good, {0, 1}, 0}});      // 3 of 5
  map.AddKeyframe(AsKeyframe(v1, 1, MatchesFor(v1, known)));
  EXPECT_EQ(map.FindLandmark(poor), nullptr);
  EXPECT_NE(map.FindLandmark(good), nullptr);
}

TEST(LocalMap, KeepsAtMostMaxKeyframesAndTheirLandmarks) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(300);
  std::vector<char> hidden(300, 0);
  for (int i = 0; i < 50; ++i) hidden[i] = 1;
  MapOptions o = Options();
  o.max_keyframes = 2;
  o.ba.window_keyframes = 2;
  o.culling.after_keyframes = 100;  // only the keyframe bound removes landmarks here
  LocalMap map(o, camera, PyramidScale{});
  const View v0 = MakeView(scene, Isometry3::Identity(), camera, 1);
  map.AddKeyframe(AsKeyframe(v0, 0));
  const std::map<int, int> known = LandmarkOfPoint(map, 0, v0);
  std::vector<View> views;
  for (int k = 1; k <= 3; ++k)
    views.push_back(MakeView(scene, Translation(0.05 * k, 0.0, 0.0), camera, 10 + k, hidden));
  for (int k = 1; k <= 3; ++k) {
    const KeyframeInsertionReport r = map.AddKeyframe(AsKeyframe(views[k - 1], k, MatchesFor(views[k - 1], known)));
    EXPECT_EQ(r.removed_keyframes, k >= 2 ? 1 : 0);
    EXPECT_LE(map.keyframes().size(), 2u);
  }
  EXPECT_EQ(map.FindKeyframe(0), nullptr);
  EXPECT_EQ(map.FindKeyframe(1), nullptr);
  for (const auto& [point, id] : known) {
    EXPECT_EQ(map.FindLandmark(id) == nullptr, !Sees(views[1], point) && !Sees(views[2], point)) << "point " << point;
  }
  for (const auto& [id, lm] : map.landmarks()) {
    for (const LandmarkObservation& obs : lm.observations) EXPECT_NE(map.FindKeyframe(obs.keyframe_id), nullptr);
  }
  map.Clear();
  EXPECT_TRUE(map.landmarks().empty());
  EXPECT_TRUE(map.keyframes().empty());
}

// Map reuse: keyframe 0 has left the map (the bound); a later keyframe at its place brings it back
// as an anchor. Its landmarks hold their positions, take over the newest keyframe's duplicates (no
// landmark of a point twice), make it covisible with the newest keyframe and stay fixed in the
// window bundle adjustment; it leaves by insertion order, not by its old id.
TEST(LocalMap, AnAnchorComesBackWithItsLandmarksAndStaysFixed) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(300);
  MapOptions o = Options();
  o.max_keyframes = 3;
  o.ba.window_keyframes = 2;
  o.culling.after_keyframes = 100;
  LocalMap map(o, camera, PyramidScale{});
  const View v0 = MakeView(scene, Isometry3::Identity(), camera, 1);
  map.AddKeyframe(AsKeyframe(v0, 0));
  std::vector<View> away;
  for (int k = 1; k <= 3; ++k) {
    away.push_back(MakeView(scene, Translation(0.6 * k, 0.0, 0.0), camera, 10 + k));
    map.AddKeyframe(AsKeyframe(away.back(), k));
  }
  ASSERT_EQ(map.FindKeyframe(0), nullptr);
  // Keyframe 4 is back at keyframe 0's place, 2 cm off (drift); without tracking matches to the
  // map its landmarks are new ones, duplicates of keyframe 0's points.
  const View v4 = MakeView(scene, Translation(0.02, 0.0, 0.0), camera, 20);
  map.AddKeyframe(AsKeyframe(v4, 4));
  AnchorKeyframe a;
  a.id = 0;
  a.timestamp_s = 0.0;
  a.T_origin_kf = Isometry3::Identity();
  a.features = v0.features;
  a.points_kf = v0.points_cam;
  a.keyframe_id = 4;
  std::map<int, int> feature_of_point;
  for (size_t j = 0; j < v4.point_of.size(); ++j) feature_of_point[v4.point_of[j]] = static_cast<int>(j);
  for (size_t i = 0; i < v0.point_of.size(); i += 2) {  // half of them verified
    const auto it = feature_of_point.find(v0.point_of[i]);
    if (it != feature_of_point.end()) a.matches.push_back({{0, static_cast<int>(i)}, {0, it->second}});
  }
  ASSERT_GT(a.matches.size(), 50u);
  const AnchorInsertionReport r = map.AddAnchor(a);
  EXPECT_TRUE(r.added);
  EXPECT_EQ(r.merged, static_cast<int>(a.matches.size()));
  EXPECT_EQ(r.created, static_cast<int>(v0.point_of.size() - a.matches.size()));
  const MapKeyframe* anchor = map.FindKeyframe(0);
  ASSERT_NE(anchor, nullptr);
  EXPECT_TRUE(anchor->anchor);
  const MapKeyframe* kf4 = map.FindKeyframe(4);
  for (const auto& [fa, fk] : a.matches) {
    const int id = anchor->LandmarkAt(fa);
    ASSERT_GE(id, 0);
    EXPECT_EQ(kf4->LandmarkAt(fk), id);
    // The older map holds: the landmark is where keyframe 0 put it, not where keyframe 4 did.
    EXPECT_LT((map.FindLandmark(id)->p_origin - scene.points[v0.point_of[fa.feature]]).norm(), 1e-9);
  }
  // Fusion merged the remaining duplicates too: each point of both views has one landmark.
  std::map<int, std::vector<int>> landmarks_of_point;
  for (size_t i = 0; i < v0.point_of.size(); ++i) {
    const int id = anchor->landmark_ids[0][i];
    if (id >= 0) landmarks_of_point[v0.point_of[i]].push_back(id);
  }
  int shared = 0;
  for (size_t j = 0; j < v4.point_of.size(); ++j) {
    const int id = kf4->landmark_ids[0][j];
    auto& ids = landmarks_of_point[v4.point_of[j]];
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) ++shared;
  }
  EXPECT_GT(shared, static_cast<int>(0.9 * a.matches.size()) * 2);
  const auto covisible = map.Covisibility(4);
  ASSERT_FALSE(covisible.empty());
  EXPECT_EQ(covisible.front().first, 0);
  const BaProblem p = BuildWindowProblem(map, camera);
  EXPECT_TRUE(p.IsFixed(0));
  EXPECT_FALSE(p.IsFixed(4));
  // Already in the map: nothing happens. The bound removes by insertion order: the anchor came
  // in after keyframe 4 (2 left for it), so 3 and 4 leave before it does.
  EXPECT_FALSE(map.AddAnchor(a).added);
  EXPECT_EQ(map.keyframes().size(), 3u);
  EXPECT_EQ(map.FindKeyframe(2), nullptr);
  for (int k = 5; k <= 7; ++k) {
    const View v = MakeView(scene, Translation(0.01 * k, 0.0, 0.0), camera, 16 + k);
    map.AddKeyframe(AsKeyframe(v, k));
    EXPECT_EQ(map.FindKeyframe(0) != nullptr, k < 7) << "keyframe " << k;
  }
  EXPECT_EQ(map.FindKeyframe(4), nullptr);
  // An anchor whose newest keyframe is not in the map is refused.
  a.keyframe_id = 99;
  EXPECT_FALSE(map.AddAnchor(a).added);
  // Matches out of range are skipped; a malformed anchor is an error that names it.
  a.keyframe_id = 7;
  a.id = 1;
  a.matches = {{{0, 100000}, {0, 0}}, {{0, 0}, {3, 0}}, {{-1, 0}, {0, 0}}};
  const AnchorInsertionReport skipped = map.AddAnchor(a);
  EXPECT_TRUE(skipped.added);
  EXPECT_EQ(skipped.merged + skipped.associated, 0);
  a.id = 2;
  a.points_kf[0].pop_back();
  EXPECT_THROW(map.AddAnchor(a), InvalidInput);
  EXPECT_EQ(map.FindKeyframe(2), nullptr);
}

// A landmark's descriptor: of its newest descriptor_observations observations, the one with the
// least median distance to the others (the first of equals) — after each new keyframe and after
// the keyframe bound removed its oldest observers (whose going leaves the choice as it was).
TEST(LocalMap, DescriptorIsTheMedoidOfTheNewestObservations) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(200);
  MapOptions o = Options();
  o.descriptor_observations = 3;
  o.max_keyframes = 5;
  o.ba.window_keyframes = 2;
  o.fuse_keyframes = 0;
  o.culling.after_keyframes = 100;
  LocalMap map(o, camera, PyramidScale{});
  std::vector<View> views;
  // Half the points leave the view after keyframe 2: their landmarks keep 3 observers, all in the
  // window, until the bound removes them one by one.
  std::vector<char> hidden(200, 0);
  for (int i = 0; i < 100; ++i) hidden[i] = 1;
  for (int k = 0; k < 9; ++k) {
    views.push_back(
        MakeView(scene, Translation(0.01 * k, 0.0, 0.0), camera, 50 + k, k >= 3 ? hidden : std::vector<char>{}, 24));
  }
  map.AddKeyframe(AsKeyframe(views[0], 0));
  const std::map<int, int> known = LandmarkOfPoint(map, 0, views[0]);
  int checked = 0, windowed = 0;
  for (int k = 1; k < 9; ++k) {
    map.AddKeyframe(AsKeyframe(views[k], k, MatchesFor(views[k], known)));
    for (const auto& [id, lm] : map.landmarks()) {
      std::vector<cv::Mat> rows;
      for (const LandmarkObservation& obs : lm.observations) {
        const MapKeyframe* kf = map.FindKeyframe(obs.keyframe_id);
        ASSERT_NE(kf, nullptr);
        rows.push_back(kf->features.points[obs.feature.set].descriptors.row(obs.feature.feature));
      }
      if (rows.size() > 3) rows.erase(rows.begin(), rows.end() - 3), ++windowed;
      int best = -1, best_median = 1000;
      for (size_t i = 0; i < rows.size(); ++i) {
        std::vector<int> d;
        for (size_t j = 0; j < rows.size(); ++j) d.push_back(DescriptorDistance(rows[i], rows[j]));
        std::sort(d.begin(), d.end());
        const int median = d[(d.size() - 1) / 2];
        if (median < best_median) best_median = median, best = static_cast<int>(i);
      }
      ASSERT_GE(best, 0);
      EXPECT_EQ(cv::norm(lm.descriptor, rows[static_cast<size_t>(best)], cv::NORM_HAMMING), 0.0)
          << "landmark " << id << " after keyframe " << k;
      ++checked;
    }
  }
  EXPECT_GT(windowed, 100);  // landmarks with more observers than the window: the bound applied
  EXPECT_GT(checked, 1000);
  EXPECT_GE(map.keyframes().begin()->first, 4);  // the bound removed the oldest keyframes
}

TEST(ProjectionSearch, FindsEachLandmarkAtItsFeature) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(300);
  const View v0 = MakeView(scene, Isometry3::Identity(), camera, 1);
  const View v1 = MakeView(scene, Translation(0.1, -0.05, 0.1), camera, 2);
  LocalMap map(Options(), camera, PyramidScale{});
  map.AddKeyframe(AsKeyframe(v0, 0));
  const FeatureGrid grid(v1.features, 640, 480);
  ProjectionSearchInput in;
  in.features = &v1.features;
  in.grid = &grid;
  // A pose 1 cm off: within the level-0 radius of 4 px at 3 m (~0.7 px per cm).
  in.T_cam_origin = (v1.T_origin_cam * Translation(0.01, 0.0, 0.0)).inverse();
  ProjectionSearchReport report;
  const auto matches =
      SearchByProjection(map.LandmarksOf({0}), in, camera, map.pyramid(), map.options().search, &report);
  const std::map<int, int> known = LandmarkOfPoint(map, 0, v0);
  int correct = 0;
  for (const LandmarkMatch& m : matches) {
    correct += known.at(v1.point_of[m.feature.feature]) == m.landmark_id ? 1 : 0;
  }
  int both = 0;
  for (const int p : v1.point_of) both += known.count(p) ? 1 : 0;
  EXPECT_GE(static_cast<int>(report.in_view.size()), both * 9 / 10);
  EXPECT_GE(correct, both * 9 / 10);
  EXPECT_EQ(correct, static_cast<int>(matches.size())) << "random descriptors: no wrong match";
}

}  // namespace
}  // namespace mmvo

namespace mmvo {
namespace {

// MarkVisible counts each listed landmark once per listing, in any order, and ignores unknown ids.
TEST(LocalMap, MarkVisibleCountsEveryListedLandmarkOnce) {
  const auto camera = test::SceneCamera();
  const auto scene = MakePointScene(100);
  const View v = MakeView(scene, Isometry3::Identity(), camera, 1);
  LocalMap map(Options(), camera, PyramidScale{});
  map.AddKeyframe(AsKeyframe(v, 0));
  std::vector<int> ids;
  for (const auto& [id, lm] : map.landmarks()) ids.push_back(id);
  ASSERT_GT(ids.size(), 20u);
  std::map<int, int> expected;
  for (const int id : ids) expected[id] = map.FindLandmark(id)->visible;
  // Ascending every other one, then descending, a repeat, ids that do not exist (below, between, above).
  std::vector<int> marks;
  for (size_t i = 0; i < ids.size(); i += 2) marks.push_back(ids[i]);
  for (size_t i = ids.size(); i-- > 0;) marks.push_back(ids[i]);
  marks.push_back(ids[3]);
  marks.push_back(ids[3]);
  marks.insert(marks.begin(), ids.front() - 5);
  marks.push_back(ids.back() + 7);
  for (const int id : marks) {
    if (expected.count(id)) ++expected[id];
  }
  map.MarkVisible(marks);
  for (const auto& [id, count] : expected) EXPECT_EQ(map.FindLandmark(id)->visible, count) << "landmark " << id;
}

}  // namespace
}  // namespace mmvo
