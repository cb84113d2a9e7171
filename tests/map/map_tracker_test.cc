// The tracker with a local map (full_map) on rendered sequences: inline bundle adjustment makes
// the sequential replay byte-identical run to run; background bundle adjustment is applied at
// frame boundaries while frames go on; a new origin starts an empty map; keyframe poses at the end.
#include <gtest/gtest.h>

#include <map>
#include <numeric>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/eval/evaluate.h"
#include "mmvo/io/trajectory_io.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

SyntheticOptions Handheld(int frames) {
  SyntheticOptions o;
  o.frames = frames;
  return o;
}

TrackerOptions FullMap() { return LoadPipelineConfig("full_map").tracker; }

struct MapRun {
  ReplaySummary summary;
  std::string trajectory, keyframes, frames;
  std::string trajectory_path, keyframes_path;
};

MapRun Replay(const TrackerOptions& options, int frames, ReplayMode mode, const std::string& tag) {
  SyntheticSequence seq(Handheld(frames));
  Tracker tracker(options, seq.camera());
  const std::string dir = test::MakeTempDir(tag);
  ReplayOptions o;
  o.trajectory_path = dir + "/traj.txt";
  o.keyframes_path = dir + "/keyframes.txt";
  o.frames_path = dir + "/frames.csv";
  o.progress = false;
  o.mode = mode;
  o.config_name = "full_map";
  MapRun r;
  r.summary = RunReplay(seq, tracker, o);
  r.trajectory = test::ReadFile(o.trajectory_path);
  r.keyframes = test::ReadFile(o.keyframes_path);
  r.frames = o.frames_path;
  r.trajectory_path = o.trajectory_path;
  r.keyframes_path = o.keyframes_path;
  return r;
}

TEST(MapTracker, FullMapEnablesTheMapWithInlineBundleAdjustmentInSequentialReplay) {
  const TrackerOptions o = FullMap();
  EXPECT_TRUE(o.map.enabled);
  EXPECT_TRUE(o.map.ba.enabled);
  EXPECT_EQ(o.map.ba.thread, "auto");
  EXPECT_FALSE(LoadPipelineConfig("full").tracker.map.enabled);  // `full` stays the thesis system
}

TEST(MapTracker, MappedDetectorsMustBeConfiguredDetectors) {
  TrackerOptions o = FullMap();
  o.map.detectors = {"orb", "sift"};
  try {
    o.Validate();
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.map.detectors"), std::string::npos) << e.what();
  }
  o.map.max_keyframes = 4;  // below the BA window
  o.map.detectors = {"orb"};
  EXPECT_THROW(o.Validate(), ConfigError);
}

TEST(MapTracker, SequentialReplayIsByteIdenticalRunToRun) {
  const MapRun a = Replay(FullMap(), 90, ReplayMode::kSequential, "map-det-a");
  const MapRun b = Replay(FullMap(), 90, ReplayMode::kSequential, "map-det-b");
  EXPECT_EQ(a.summary.tracked_frames, 90);
  EXPECT_GE(a.summary.keyframes, 3);
  EXPECT_GE(a.summary.ba.Summary("ba_solve").count, 2) << "bundle adjustment ran";
  ASSERT_FALSE(a.summary.map_matches.empty());
  EXPECT_GT(
      std::accumulate(a.summary.map_matches.begin(), a.summary.map_matches.end(), 0.0) / a.summary.map_matches.size(),
      100.0)
      << "frames were tracked against the map";
  EXPECT_FALSE(a.trajectory.empty());
  EXPECT_EQ(a.trajectory, b.trajectory);
  EXPECT_EQ(a.keyframes, b.keyframes);
  // One keyframe line per keyframe, after the origin marker; refined, so not the poses written
  // for those frames when they were tracked (the trajectory is causal and never rewritten).
  EXPECT_EQ(ReadTumTrajectory(a.keyframes_path).size(), static_cast<size_t>(a.summary.keyframes));
  EXPECT_NE(a.keyframes.find("# origin 0\n"), std::string::npos);
  const Trajectory frames = ReadTumTrajectory(a.trajectory_path);
  int refined = 0;
  for (const StampedPose& k : ReadTumTrajectory(a.keyframes_path)) {
    for (const StampedPose& f : frames) {
      if (f.timestamp_s == k.timestamp_s && !f.T_world_cam.isApprox(k.T_world_cam, 1e-9)) ++refined;
    }
  }
  EXPECT_GE(refined, 1);
}

// Background BA: no solve runs on the tracking thread (no "ba" stage), frames are tracked while a
// solve runs, and results are taken in at a later frame boundary.
TEST(MapTracker, BackgroundBundleAdjustmentIsAppliedWhileFramesGoOn) {
  TrackerOptions o = FullMap();
  o.map.ba.thread = "background";
  SyntheticSequence seq(Handheld(120));
  Tracker tracker(o, seq.camera());
  RgbdFrame frame;
  int applied = 0, in_flight = 0, tracked = 0;
  std::vector<int> keyframes;
  while (seq.Next(&frame).status == ReadStatus::kOk) {
    const FrameResult r = tracker.Track(frame);
    tracked += r.state == TrackingState::kTracking ? 1 : 0;
    EXPECT_EQ(r.stage_ms.count("ba"), 0u) << "frame " << r.frame_index << " ran a solve";
    if (r.new_keyframe_index >= 0) keyframes.push_back(r.frame_index);
    if (r.ba_applied) {
      ++applied;
      EXPECT_GT(r.ba_solve_ms, 0.0);
      ASSERT_FALSE(keyframes.empty());
      EXPECT_GT(r.frame_index, keyframes.front()) << "a result is taken after the keyframe that asked for it";
    }
    in_flight += r.ba_in_flight ? 1 : 0;
  }
  std::printf("background BA: %zu keyframes, %d results applied, %d frames tracked while a solve ran\n",
              keyframes.size(), applied, in_flight);
  EXPECT_EQ(tracked, 120);
  EXPECT_GE(applied, 2);
  EXPECT_GE(in_flight, 1) << "frames were tracked while a solve ran: none waited for it";
  tracker.FinishMapping();
  EXPECT_EQ(tracker.KeyframePoses().size(), keyframes.size());
}

// Frames 60-79 are black without depth: tracking is lost, and without relocalisation origin 1
// starts at frame 80 with an empty map, and is tracked against its own landmarks.
TEST(MapTracker, ANewOriginStartsAnEmptyMap) {
  SyntheticOptions so = Handheld(120);
  so.black_frames = {"60-79"};
  so.black_frames_zero_depth = true;
  SyntheticSequence seq(so);
  TrackerOptions options = FullMap();
  options.reloc.enabled = false;
  Tracker tracker(options, seq.camera());
  RgbdFrame frame;
  std::vector<FrameResult> r;
  while (seq.Next(&frame).status == ReadStatus::kOk) r.push_back(tracker.Track(frame));
  ASSERT_EQ(r.size(), 120u);
  ASSERT_TRUE(r[80].new_origin);
  EXPECT_EQ(r[80].origin_id, 1);
  // The new origin's first keyframe is the whole map: what the next frame sees of it is at most
  // that keyframe's features.
  EXPECT_LE(r[81].num_map_in_view, r[80].num_features);
  EXPECT_GT(r[81].num_map_matches, 100);
  for (int i = 81; i < 120; ++i) EXPECT_EQ(r[i].origin_id, 1) << i;
  const auto& kfs = tracker.KeyframePoses();
  int origin1 = 0;
  for (const KeyframePose& k : kfs) origin1 += k.origin_id == 1 ? 1 : 0;
  EXPECT_GE(origin1, 1);
  const auto first1 = std::find_if(kfs.begin(), kfs.end(), [](const KeyframePose& k) { return k.origin_id == 1; });
  EXPECT_EQ(first1->frame_index, 80);
  EXPECT_TRUE(first1->T_origin_kf.isApprox(Isometry3::Identity()));
}

}  // namespace
}  // namespace mmvo
