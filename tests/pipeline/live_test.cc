// Live input (LiveTracking): the same loop as a replay, fed from another thread. With the `queue`
// policy every frame is processed and the poses are the sequential replay's; with `latest` a busy
// processor drops frames instead of queueing them; stamps that go backwards are refused; the IMU is
// handed over frame by frame as for files.
#include "mmvo/pipeline/live.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

// Records what it is given; Process takes `process_ms`.
class FakeProcessor : public FrameProcessor {
 public:
  explicit FakeProcessor(double process_ms = 0.0) : process_ms_(process_ms) {}
  PreparedFrame Prepare(const RgbdFrame& frame) override {
    PreparedFrame p;
    p.frame = frame;
    return p;
  }
  FrameResult Process(PreparedFrame prepared) override {
    if (process_ms_ > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(process_ms_));
    FrameResult r;
    r.frame_index = prepared.frame.index;
    r.timestamp_s = prepared.frame.timestamp_s;
    r.origin_id = 0;
    r.state = TrackingState::kTracking;
    imu_count_at_frame.push_back(static_cast<int>(imu.size()));
    return r;
  }
  void AddImu(const ImuSample& s) override { imu.push_back(s.timestamp_s); }
  std::vector<double> imu;
  std::vector<int> imu_count_at_frame;

 private:
  double process_ms_;
};

RgbdFrame Frame(double t) {
  RgbdFrame f;
  f.timestamp_s = t;
  return f;
}

TEST(LiveTracking, QueuePolicyGivesTheSequentialReplaysPoses) {
  SyntheticOptions o;
  o.frames = 30;
  PipelineConfig config = LoadPipelineConfig(FindConfigFile("full_map"));
  // Deterministic mapping in both, and the time budget on its nominal clock (live input would
  // measure, and its choices would then follow the machine's load).
  ApplyConfigOverrides({"tracker.map.ba.thread=inline", "tracker.budget.clock=nominal"}, &config);

  SyntheticSequence replayed(o);
  Tracker reference(config.tracker, replayed.camera());
  const std::string dir = test::MakeTempDir("live_queue");
  ReplayOptions ro;
  ro.trajectory_path = dir + "/traj.txt";
  ro.frames_path = dir + "/frames.csv";
  ro.progress = false;
  RunReplay(replayed, reference, ro);
  const std::vector<KeyframePose> expected_keyframes = reference.KeyframePoses();

  SyntheticSequence live_seq(o);
  Tracker tracker(config.tracker, live_seq.camera());
  LiveOptions lo;
  lo.policy = "queue";
  lo.keep_timings = true;
  LiveTracking live(tracker, lo);
  std::thread driver([&] {
    // The IMU ahead of the frames, as a driver delivers it; frames as fast as they are taken.
    size_t next_imu = 0;
    for (;;) {
      RgbdFrame f;  // fresh buffers: the pushed frame's images are not copied
      if (live_seq.Next(&f).status != ReadStatus::kOk) break;
      while (next_imu < live_seq.Imu().size() && live_seq.Imu()[next_imu].timestamp_s <= f.timestamp_s + 0.02) {
        live.PushImu(live_seq.Imu()[next_imu++]);
      }
      ASSERT_TRUE(live.PushFrame(f));
    }
    while (next_imu < live_seq.Imu().size()) live.PushImu(live_seq.Imu()[next_imu++]);
    live.Close();
  });
  std::vector<FrameResult> results;
  const ReplaySummary s = live.Run([&](const FrameResult* r, const LiveFrameInfo& info) {
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(info.position, static_cast<int>(results.size()));
    EXPECT_GE(info.latency_ms, 0.0);
    // Delivered with the pose, before a keyframe's map insertion: no insertion time in it yet.
    EXPECT_EQ(r->stage_ms.at("total"), r->stage_ms.at("pose")) << "frame " << r->frame_index;
    results.push_back(*r);
  });
  driver.join();
  EXPECT_GE(
      std::count_if(results.begin(), results.end(), [](const FrameResult& r) { return r.new_keyframe_index >= 0; }), 2);
  // The summary counts the complete frames: the insertions' time is in its totals.
  EXPECT_GT(s.timings.Summary("total").mean_ms, s.timings.Summary("pose").mean_ms);
  EXPECT_EQ(s.frames, 30);
  EXPECT_EQ(s.dropped_frames, 0);
  EXPECT_GT(s.imu_prior_frames, 0);
  ASSERT_EQ(results.size(), 30u);
  // The replay's trajectory file holds the same poses (written with 7 decimals).
  const std::string traj = test::ReadFile(ro.trajectory_path);
  for (const FrameResult& r : results) {
    char line[64];
    std::snprintf(line, sizeof(line), "%.6f %.7f", r.timestamp_s, r.T_origin_cam.translation().x());
    EXPECT_NE(traj.find(line), std::string::npos)
        << line << " inliers " << r.num_inliers << " features " << r.num_features << " imu " << r.imu_prior << " kf "
        << r.keyframe_index;
  }
  const std::vector<KeyframePose> keyframes = tracker.KeyframePoses();
  ASSERT_EQ(keyframes.size(), expected_keyframes.size());
  for (size_t k = 0; k < keyframes.size(); ++k) {
    EXPECT_EQ(keyframes[k].frame_index, expected_keyframes[k].frame_index);
    EXPECT_TRUE(keyframes[k].T_origin_kf.isApprox(expected_keyframes[k].T_origin_kf, 0.0)) << k;
  }
}

TEST(LiveTracking, LatestPolicyDropsWhatItCannotProcessInTime) {
  FakeProcessor processor(20.0);
  LiveTracking live(processor, LiveOptions{});
  std::thread driver([&] {
    for (int i = 0; i < 40; ++i) {
      live.PushFrame(Frame(1.0 + i * 0.001));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // 500 Hz against 50 Hz processing
    }
    live.Close();
  });
  int processed = 0, dropped = 0, last_position = -1;
  const ReplaySummary s = live.Run([&](const FrameResult* r, const LiveFrameInfo& info) {
    EXPECT_GT(info.position, last_position);
    last_position = info.position;
    (r != nullptr ? processed : dropped) += 1;
    EXPECT_EQ(info.dropped, r == nullptr);
  });
  driver.join();
  EXPECT_EQ(processed + dropped, 40);  // every frame pushed is accounted for, in order
  EXPECT_GT(dropped, 10);
  EXPECT_EQ(s.frames, processed);
  EXPECT_EQ(s.dropped_frames, dropped);
}

TEST(LiveTracking, StampsThatDoNotIncreaseAreRefused) {
  FakeProcessor processor;
  LiveTracking live(processor, LiveOptions{});
  std::string why;
  EXPECT_TRUE(live.PushFrame(Frame(5.0)));
  EXPECT_FALSE(live.PushFrame(Frame(4.9), &why));
  EXPECT_NE(why.find("4.900000 s is not after the previous frame's 5.000000 s"), std::string::npos) << why;
  EXPECT_FALSE(live.PushFrame(Frame(5.0), &why));
  EXPECT_FALSE(live.PushFrame(Frame(std::nan("")), &why));
  EXPECT_NE(why.find("not a finite number"), std::string::npos);
  EXPECT_EQ(live.RejectedFrames(), 3);
  live.Close();
  EXPECT_FALSE(live.PushFrame(Frame(6.0), &why));
  EXPECT_NE(why.find("closed"), std::string::npos);
  const ReplaySummary s = live.Run({});
  EXPECT_EQ(s.frames, 1);
}

TEST(LiveTracking, ImuIsHandedOverUpToTheSampleThatClosesEachFrame) {
  FakeProcessor processor;
  LiveOptions o;
  o.policy = "queue";
  o.imu_wait_ms = 2000.0;  // the closing sample comes late: the frame waits for it
  LiveTracking live(processor, o);
  for (double t : {0.90, 0.95, 1.00}) {
    ImuSample s;
    s.timestamp_s = t;
    live.PushImu(s);
  }
  ASSERT_TRUE(live.PushFrame(Frame(1.02)));
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (double t : {1.05, 1.10}) {
      ImuSample s;
      s.timestamp_s = t;
      live.PushImu(s);
    }
    live.Close();
  });
  live.Run({});
  late.join();
  ASSERT_EQ(processor.imu_count_at_frame.size(), 1u);
  EXPECT_EQ(processor.imu_count_at_frame[0], 4);  // 0.90, 0.95, 1.00 and 1.05 (the first after 1.02)
}

TEST(LiveOptions, ErrorsNameTheOption) {
  LiveOptions o;
  o.policy = "newest";
  EXPECT_THROW(o.Validate(), ConfigError);
  o = LiveOptions{};
  o.queue_frames = 0;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = LiveOptions{};
  o.imu_wait_ms = -1;
  EXPECT_THROW(o.Validate(), ConfigError);
}

}  // namespace
}  // namespace mmvo
