// Relocalisation end to end on rendered sequences (tracker.reloc, default `full_map`): a black-out
// the motion prior cannot bridge ends in the same origin; a kidnapped camera (a jump cut to a
// place seen 20 s earlier) relocalises within a few frames; a jump to unmapped ground gives no
// relocalisation and, after reloc.max_wait_s, a new origin. Map reuse (tracker.map.reuse): with a
// map too small to hold the loop, a camera that comes back finds the keyframes of its start.
#include <gtest/gtest.h>

#include <cstdio>

#include "common/test_support.h"
#include "mmvo/eval/evaluate.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

// The handheld path comes back over its start after ~19 s: at 20 s the camera sees what it saw
// at 1-1.5 s; at 26 s it is 2.7 m and 113 degrees away from where it was at 0.5 s.
constexpr int kFrames = 780;

SyntheticOptions Scene() {
  SyntheticOptions o;
  o.frames = kFrames;
  return o;
}

struct Frames {
  std::vector<RgbdFrame> frames;
  Trajectory truth;  // per frame
  PinholeCamera camera;
};

Frames Read(const SyntheticOptions& o) {
  test::RenderedScene scene = test::RenderOnce(o);
  Frames f;
  f.camera = scene.camera;
  RgbdFrame frame;
  while (scene.sequence.Next(&frame).status == ReadStatus::kOk) f.frames.push_back(frame);
  f.truth = scene.sequence.GroundTruth();
  return f;
}

std::vector<FrameResult> TrackAll(const Frames& f, const TrackerOptions& options) {
  Tracker tracker(options, f.camera);
  std::vector<FrameResult> out;
  for (const RgbdFrame& frame : f.frames) out.push_back(tracker.Track(frame));
  return out;
}

// ATE of the frames of origin 0 (the frames' truth relative to frame 0's).
double AteOrigin0(const Frames& f, const std::vector<FrameResult>& r) {
  Trajectory poses;
  for (const FrameResult& x : r) {
    if (x.origin_id == 0) poses.push_back({x.timestamp_s, x.T_origin_cam});
  }
  return EvaluateTrajectory(f.truth, SingleOrigin(poses), EvalOptions{}).ate_m.rmse;
}

TrackerOptions FullMap(bool reloc) {
  TrackerOptions o = LoadPipelineConfig("full_map").tracker;
  o.reloc.enabled = reloc;
  return o;
}

Frames DarkHead() {
  // The first 700 frames with frames 510-599 black and without depth (3 s: 17-20 s).
  Frames dark = Read(Scene());
  dark.frames.resize(700);
  for (int i = 510; i < 600; ++i) {
    dark.frames[i].color = cv::Mat(dark.frames[i].color.size(), CV_8UC3, cv::Scalar::all(0));
    dark.frames[i].depth_raw = cv::Mat(dark.frames[i].depth_raw.size(), CV_16UC1, cv::Scalar::all(0));
  }
  return dark;
}

TEST(Relocalisation, ABlackOutEndsInTheSameOrigin) {
  Frames clean = Read(Scene());
  clean.frames.resize(700);
  const Frames dark = DarkHead();

  Frames head = dark;
  head.frames.resize(620);
  const std::vector<FrameResult> before = TrackAll(head, FullMap(false));
  int origins_before = 0;
  for (const FrameResult& x : before) origins_before += x.new_origin ? 1 : 0;
  EXPECT_EQ(origins_before, 2) << "without relocalisation the black-out starts a new origin";

  const std::vector<FrameResult> r = TrackAll(dark, FullMap(true));
  int origins = 0, relocalised = 0, first_after = -1;
  for (const FrameResult& x : r) {
    origins += x.new_origin ? 1 : 0;
    relocalised += x.relocalised ? 1 : 0;
    if (x.frame_index >= 600 && first_after < 0 && x.state == TrackingState::kTracking) first_after = x.frame_index;
  }
  EXPECT_EQ(origins, 1);
  EXPECT_GE(relocalised, 1);
  ASSERT_GE(first_after, 600);
  EXPECT_LT(first_after, 610) << "tracked again within 10 frames of the black-out's end";
  for (int i = first_after; i < 700; ++i) {
    EXPECT_EQ(r[i].origin_id, 0) << i;
    EXPECT_NE(r[i].state, TrackingState::kLost) << i;
  }
  const double ate = AteOrigin0(dark, r);
  const double ate_clean = AteOrigin0(clean, TrackAll(clean, FullMap(true)));
  std::printf("black-out: first tracked frame after it %d, %d relocalised; ATE %.4f m (without the black-out %.4f m)\n",
              first_after, relocalised, ate, ate_clean);
  EXPECT_LT(ate, 1.3 * ate_clean + 0.002);
}

// A black-out longer than reloc.max_wait_s: origin 1 starts after it, and its first keyframe,
// where the camera comes back over origin 0's ground, links it to origin 0.
TEST(Relocalisation, ANewOriginOnMappedGroundIsLinkedToTheOldOne) {
  const Frames dark = DarkHead();
  TrackerOptions options = FullMap(true);
  options.reloc.max_wait_s = 1.0;
  const std::vector<FrameResult> r = TrackAll(dark, options);
  int anchor = -1, links = 0;
  const OriginLink* link = nullptr;
  for (const FrameResult& x : r) {
    if (x.new_origin && x.origin_id == 1) anchor = x.frame_index;
    if (x.link) {
      ++links;
      link = &*x.link;
    }
  }
  ASSERT_GE(anchor, 600);
  ASSERT_EQ(links, 1);
  EXPECT_EQ(link->from_origin, 1);
  EXPECT_EQ(link->to_origin, 0);
  EXPECT_LT(link->frame_index, anchor + 30);
  const Isometry3 truth = dark.truth[0].T_world_cam.inverse() * dark.truth[anchor].T_world_cam;
  const Isometry3 err = truth.inverse() * link->T_to_from;
  const double t_err = err.translation().norm();
  const double r_err = Eigen::AngleAxisd(err.rotation()).angle() * 180.0 / M_PI;
  const double sigma_m = std::sqrt(link->covariance.topLeftCorner<3, 3>().trace());
  std::printf("link 1 -> 0 at frame %d (origin 1 anchored at %d): error %.4f m %.3f deg, sigma %.4f m\n",
              link->frame_index, anchor, t_err, r_err, sigma_m);
  EXPECT_LT(t_err, 0.03);
  EXPECT_LT(r_err, 1.0);
  EXPECT_GT(sigma_m, 0.0);
  EXPECT_LT(sigma_m, 0.02);
}

TEST(Relocalisation, AKidnappedCameraRelocalisesWithinFiveFrames) {
  const Frames seq = Read(Scene());
  // Frames 0-779, then a cut to frames 15-134: a place seen 25.5 s earlier, out of view at the cut.
  Frames f;
  f.camera = seq.camera;
  std::vector<int> source;
  for (int i = 0; i < kFrames; ++i) source.push_back(i);
  const int cut = kFrames;
  for (int i = 15; i < 135; ++i) source.push_back(i);
  for (size_t k = 0; k < source.size(); ++k) {
    RgbdFrame frame = seq.frames[source[k]];
    frame.index = static_cast<int>(k);
    frame.timestamp_s = seq.frames[0].timestamp_s + k / 30.0;
    frame.depth_timestamp_s = frame.timestamp_s;
    f.frames.push_back(frame);
  }
  const std::vector<FrameResult> r = TrackAll(f, FullMap(true));
  int reloc_frame = -1;
  for (size_t k = cut; k < r.size() && reloc_frame < 0; ++k) {
    if (r[k].relocalised) reloc_frame = static_cast<int>(k);
  }
  ASSERT_GE(reloc_frame, cut) << "never relocalised";
  EXPECT_LT(reloc_frame, cut + 5);
  const Isometry3 T0 = seq.truth[0].T_world_cam;
  double worst_m = 0.0;
  for (size_t k = 0; k < r.size(); ++k) {
    EXPECT_EQ(r[k].new_origin, k == 0) << k;
    if (static_cast<int>(k) < reloc_frame || !r[k].HasPose()) continue;
    const Isometry3 truth = T0.inverse() * seq.truth[source[k]].T_world_cam;
    worst_m = std::max(worst_m, (truth.translation() - r[k].T_origin_cam.translation()).norm());
  }
  const Isometry3 truth = T0.inverse() * seq.truth[source[reloc_frame]].T_world_cam;
  const double err = (truth.translation() - r[reloc_frame].T_origin_cam.translation()).norm();
  std::printf("kidnap at frame %d: relocalised at %d against keyframe %d, position error %.4f m (worst after %.4f m)\n",
              cut, reloc_frame, r[reloc_frame].reloc_keyframe_index, err, worst_m);
  EXPECT_LT(err, 0.03);
  EXPECT_LT(worst_m, 0.05);
}

TEST(Relocalisation, UnmappedGroundIsNotRelocalisedAndANewOriginFollows) {
  SyntheticOptions o = Scene();
  o.frames = 200;
  SyntheticOptions other = o;
  other.frames = 100;
  other.seed = 7;  // another room's textures
  const Frames a = Read(o), b = Read(other);
  Frames f;
  f.camera = a.camera;
  for (const RgbdFrame& x : a.frames) f.frames.push_back(x);
  for (const RgbdFrame& x : b.frames) f.frames.push_back(x);
  for (size_t k = 0; k < f.frames.size(); ++k) {
    f.frames[k].index = static_cast<int>(k);
    f.frames[k].timestamp_s = a.frames[0].timestamp_s + k / 30.0;
  }
  TrackerOptions options = FullMap(true);
  options.reloc.max_wait_s = 1.0;
  const std::vector<FrameResult> r = TrackAll(f, options);
  int attempts = 0, new_origin_at = -1, loss_at = -1;
  for (size_t k = 200; k < r.size(); ++k) {
    EXPECT_FALSE(r[k].relocalised) << k << " relocalised against keyframe " << r[k].reloc_keyframe_index;
    EXPECT_FALSE(r[k].link) << k << " linked to keyframe " << r[k].link->keyframe_index;
    attempts += r[k].reloc_attempted ? 1 : 0;
    if (r[k].loss_event && loss_at < 0) loss_at = static_cast<int>(k);
    if (r[k].new_origin && new_origin_at < 0) new_origin_at = static_cast<int>(k);
    if (new_origin_at < 0 && r[k].state == TrackingState::kLost) {
      EXPECT_FALSE(r[k].HasPose()) << k;
    }
  }
  EXPECT_GT(attempts, 10);
  ASSERT_GE(loss_at, 200);
  ASSERT_GE(new_origin_at, loss_at);
  EXPECT_NEAR(r[new_origin_at].timestamp_s - r[loss_at].timestamp_s, 1.0, 0.05);
  EXPECT_EQ(r[new_origin_at].origin_id, 1);
}

// A map of 12 keyframes forgets the start long before the path comes back over it (~19 s): map
// reuse brings keyframes of the first seconds back as anchors then, only keyframes that had left
// the map, and the poses are no worse for it (the rendered scene barely drifts: the gain shows on
// recorded revisits, docs/benchmarks/relocalisation.md).
TEST(Relocalisation, MapReuseBringsBackTheStartWhenTheCameraReturns) {
  const Frames f = Read(Scene());
  TrackerOptions o = FullMap(true);
  o.map.max_keyframes = 12;
  TrackerOptions off = o;
  off.map.reuse.enabled = false;
  const std::vector<FrameResult> r = TrackAll(f, o);
  int origins = 0, losses = 0, anchors = 0, start_anchors = 0;
  for (const FrameResult& x : r) {
    origins += x.new_origin ? 1 : 0;
    losses += x.loss_event ? 1 : 0;
    if (x.map_anchor_keyframe < 0) continue;
    ++anchors;
    // Older than the map's 12 keyframes (a keyframe every ~16 frames here).
    EXPECT_LT(x.map_anchor_keyframe, x.frame_index - 100) << "frame " << x.frame_index;
    if (x.frame_index >= 540 && x.map_anchor_keyframe < 90) ++start_anchors;
  }
  const double ate = AteOrigin0(f, r);
  const double ate_off = AteOrigin0(f, TrackAll(f, off));
  std::printf("map reuse: %d anchors (%d of the first 3 s on the return); ATE %.4f m (without reuse %.4f m)\n", anchors,
              start_anchors, ate, ate_off);
  EXPECT_EQ(origins, 1);
  EXPECT_EQ(losses, 0);
  EXPECT_GE(start_anchors, 1);
  EXPECT_LT(ate, 1.2 * ate_off + 0.001);
}

// Map reuse keeps the keyframe database without relocalisation: a loss then starts a new origin
// at once (the thesis's rule) while the map still brings its start back.
TEST(Relocalisation, MapReuseWorksWithRelocalisationOff) {
  const Frames f = Read(Scene());
  TrackerOptions o = FullMap(false);
  o.map.max_keyframes = 12;
  ASSERT_TRUE(o.map.reuse.enabled);
  int anchors = 0, attempts = 0;
  for (const FrameResult& x : TrackAll(f, o)) {
    anchors += x.map_anchor_keyframe >= 0 ? 1 : 0;
    attempts += x.reloc_attempted ? 1 : 0;
  }
  EXPECT_GE(anchors, 1);
  EXPECT_EQ(attempts, 0);
}

}  // namespace
}  // namespace mmvo
