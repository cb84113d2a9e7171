// Relocalisation against a keyframe database of rendered keyframes (true poses): the right pose
// from a frame between them, and the bad cases — an empty database, a frame without features, a
// candidate that fails verification, another room (no false relocalisation). Also prints the cost
// of an attempt against 100 and 1,000 keyframes.
#include "mmvo/reloc/relocalise.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "mmvo/core/timing.h"
#include "mmvo/features/extractor.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "reloc/reloc_views.h"

namespace mmvo {
namespace {

using View = test::RelocView;

std::vector<View> Render(int frames, int seed, const std::vector<int>& keep, PinholeCamera* camera) {
  SyntheticOptions o;
  o.frames = frames;
  o.seed = seed;
  SyntheticSequence seq(o);
  *camera = seq.camera();
  FeatureExtractor extractor(LoadPipelineConfig("full").tracker.features);
  std::vector<View> out;
  RgbdFrame f;
  while (seq.Next(&f).status == ReadStatus::kOk) {
    if (std::find(keep.begin(), keep.end(), f.index) == keep.end()) continue;
    out.push_back(test::MakeView(f, seq.GroundTruth()[f.index].T_world_cam, &extractor));
  }
  return out;
}

using test::EntryOf;

class RelocaliseTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    views_ = new std::vector<View>(Render(100, 1, {0, 30, 45, 60, 90}, &camera_));
    PinholeCamera unused;
    other_ = new std::vector<View>(Render(1, 7, {0}, &unused));
  }
  static void TearDownTestSuite() {
    delete views_;
    delete other_;
  }
  static std::vector<View>* views_;
  static std::vector<View>* other_;
  static PinholeCamera camera_;

  void SetUp() override { place_ = CreatePlaceDescriptor(options_.place); }
  // The database of keyframes 0, 30, 60 and 90.
  KeyframeDatabase Database() const {
    KeyframeDatabase db(options_.max_memory_mb);
    for (const View& v : *views_) {
      if (v.frame.index != 45) db.Add(EntryOf(v, *place_, camera_));
    }
    return db;
  }
  RelocQuery Query(const View& v) const { return {&v.features, &v.frame, place_->Describe(v.frame.color), {0}}; }
  const View& Frame45() const { return (*views_)[2]; }

  RelocOptions options_;
  std::unique_ptr<PlaceDescriptor> place_;
};

std::vector<View>* RelocaliseTest::views_ = nullptr;
std::vector<View>* RelocaliseTest::other_ = nullptr;
PinholeCamera RelocaliseTest::camera_;

TEST_F(RelocaliseTest, FindsTheFramesPoseBetweenKeyframes) {
  const KeyframeDatabase db = Database();

  const View& q = Frame45();
  const RelocReport r = Relocalise(options_, db, *place_, Query(q), camera_);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_TRUE(r.keyframe_index == 30 || r.keyframe_index == 60) << r.keyframe_index;
  EXPECT_GE(r.inliers, options_.min_inliers);
  const Isometry3 err = q.T_world_cam.inverse() * r.T_origin_cam;
  const double t_err = err.translation().norm();
  const double r_err = Eigen::AngleAxisd(err.rotation()).angle() * 180.0 / M_PI;
  std::printf("relocalised against %d: %d inliers, %d candidates, error %.4f m %.3f deg, %.2f ms\n", r.keyframe_index,
              r.inliers, r.candidates, t_err, r_err, r.ms);
  EXPECT_LT(t_err, 0.01);
  EXPECT_LT(r_err, 0.5);
  ASSERT_FALSE(r.tried.empty());
  EXPECT_TRUE(r.tried.back().failure.empty());
  EXPECT_GT(r.tried.back().depth_agreement, options_.min_depth_agreement);
  // The covariance from hundreds of inliers: positive, sub-millimetre to a few millimetres.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(r.covariance_cam);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  const double sigma_m = std::sqrt(r.covariance_cam.topLeftCorner<3, 3>().trace());
  EXPECT_LT(sigma_m, 0.005);
  EXPECT_GT(sigma_m, 1e-5);
}

TEST_F(RelocaliseTest, EmptyDatabaseAndAFrameWithoutFeaturesFailCleanly) {
  const KeyframeDatabase empty(options_.max_memory_mb);
  RelocReport r = Relocalise(options_, empty, *place_, Query(Frame45()), camera_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "empty keyframe database");
  EXPECT_EQ(r.candidates, 0);

  const KeyframeDatabase db = Database();
  const FrameFeatures none;
  RelocQuery q = Query(Frame45());
  q.features = &none;
  r = Relocalise(options_, db, *place_, q, camera_);
  EXPECT_FALSE(r.success);
  ASSERT_FALSE(r.tried.empty());
  EXPECT_EQ(r.tried.front().failure, "the frame has no point features");
  // A black frame: its thumbnail is like nothing, so no keyframe is a candidate.
  View black = Frame45();
  black.frame.color = cv::Mat(black.frame.color.size(), CV_8UC3, cv::Scalar::all(0));  // not the shared buffer
  r = Relocalise(options_, db, *place_, Query(black), camera_);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.candidates, 0);
}

TEST_F(RelocaliseTest, ACandidateThatFailsVerificationGivesNoPose) {
  KeyframeDatabase db(options_.max_memory_mb);
  // Keyframe 30's descriptors with its 3D points shuffled: matches that no pose explains.
  DatabaseKeyframe bad = EntryOf((*views_)[1], *place_, camera_);
  std::vector<Vec3> shuffled = bad.points_kf;
  cv::RNG rng(3);
  for (size_t i = shuffled.size() - 1; i > 0; --i)
    std::swap(shuffled[i], shuffled[rng.uniform(0, static_cast<int>(i + 1))]);
  bad.points_kf = shuffled;
  db.Add(bad);
  RelocReport r = Relocalise(options_, db, *place_, Query(Frame45()), camera_);
  EXPECT_FALSE(r.success);
  ASSERT_EQ(r.tried.size(), 1u);
  EXPECT_FALSE(r.tried[0].failure.empty());
  std::printf("shuffled points: %s (%d matches, %d inliers)\n", r.tried[0].failure.c_str(), r.tried[0].matches,
              r.tried[0].inliers);
  // Right points, wrong depth: the keyframe's points twice as far (a scene of another size) fail
  // the depth check though the pixels fit.
  DatabaseKeyframe scaled = EntryOf((*views_)[1], *place_, camera_);
  for (Vec3& p : scaled.points_kf) p *= 2.0;
  KeyframeDatabase db2(options_.max_memory_mb);
  db2.Add(scaled);
  r = Relocalise(options_, db2, *place_, Query(Frame45()), camera_);
  EXPECT_FALSE(r.success);
  ASSERT_EQ(r.tried.size(), 1u);
  std::printf("doubled depth: %s (%d inliers, depth agreement %.2f over %d)\n", r.tried[0].failure.c_str(),
              r.tried[0].inliers, r.tried[0].depth_agreement, r.tried[0].depth_checked);
}

TEST_F(RelocaliseTest, AnotherRoomIsNotRelocalised) {
  const KeyframeDatabase db = Database();
  RelocOptions any = options_;
  any.min_similarity = -1.0;  // every keyframe a candidate: verification alone must refuse
  any.max_candidates = 10;
  const RelocReport r = Relocalise(any, db, *place_, Query((*other_)[0]), camera_);
  EXPECT_FALSE(r.success) << "relocalised against " << r.keyframe_index;
  EXPECT_EQ(r.tried.size(), 4u);
}

TEST_F(RelocaliseTest, CostOfAnAttemptAgainst100And1000Keyframes) {
  const View& q = Frame45();
  for (int n : {100, 1000}) {
    KeyframeDatabase db(1024.0);
    // The four real keyframes among n - 4 of another room's view (similar enough to be compared).
    for (int i = 0; i < n; ++i) {
      DatabaseKeyframe e =
          EntryOf(i % 25 == 0 ? (*views_)[(i / 25) % 4 == 2 ? 3 : (i / 25) % 4] : (*other_)[0], *place_, camera_);
      e.id = i;
      db.Add(std::move(e));
    }
    const RelocQuery query = Query(q);
    Relocalise(options_, db, *place_, query, camera_);  // warm-up
    const Stopwatch sw;
    const int reps = 5;
    RelocReport r;
    for (int k = 0; k < reps; ++k) r = Relocalise(options_, db, *place_, query, camera_);
    std::printf("attempt against %d keyframes: %.2f ms (success %d, %d candidates, %zu verified)\n", n,
                sw.ElapsedMs() / reps, r.success ? 1 : 0, r.candidates, r.tried.size());
    EXPECT_TRUE(r.success);
  }
}

}  // namespace
}  // namespace mmvo
