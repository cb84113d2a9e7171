#include "mmvo/pipeline/benchmark.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "common/test_support.h"
#include "looped_sequence.h"
#include "mmvo/core/error.h"
#include "mmvo/io/dataset.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/synth/sequence_writer.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

TEST(Benchmark, MeasuresFramesAfterWarmupWithStagesAndFeatureCounts) {
  SyntheticOptions o;
  o.frames = 20;
  SyntheticSequence seq(o);
  Tracker tracker(LoadPipelineConfig("orb").tracker, seq.camera());
  BenchmarkOptions options;
  options.frames = 12;
  options.warmup_frames = 3;
  options.progress = false;
  const BenchmarkResult r = RunBenchmark(seq, tracker, options);
  EXPECT_EQ(r.frames, 12);
  for (const char* stage : {"extraction", "matching", "motion", "total"}) {
    EXPECT_EQ(r.timings.Summary(stage).count, 12) << stage;
  }
  EXPECT_GT(r.timings.Summary("total").mean_ms, 0.0);
  EXPECT_GE(r.timings.Summary("total").mean_ms, r.timings.Summary("extraction").mean_ms);
  ASSERT_TRUE(r.features.count("orb"));
  EXPECT_GT(r.features.at("orb").Summary("count").mean_ms, 300.0);
  const std::string json = BenchmarkJson(r);
  for (const char* key :
       {"\"frames\":12", "\"stages\":{", "\"total\":{\"mean_ms\":", "\"p95_ms\"", "\"features\":{\"orb\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }
  EXPECT_NE(BenchmarkText(r).find("total"), std::string::npos);
}

// Raises `stop` (as mmvo_bench's signal handler does) when the reader hands out frame `at`.
class StopAtFrame final : public SequenceReader {
 public:
  StopAtFrame(SequenceReader& inner, int at, std::atomic<bool>* stop) : inner_(inner), at_(at), stop_(stop) {}
  std::string Name() const override { return inner_.Name(); }
  int NumFrames() const override { return inner_.NumFrames(); }
  ReadResult Next(RgbdFrame* frame) override {
    if (++read_ == at_) stop_->store(true);
    return inner_.Next(frame);
  }
  const Trajectory& GroundTruth() const override { return inner_.GroundTruth(); }
  const ImuSamples& Imu() const override { return inner_.Imu(); }
  std::vector<double> FrameTimestamps() const override { return inner_.FrameTimestamps(); }

 private:
  SequenceReader& inner_;
  int at_, read_ = 0;
  std::atomic<bool>* stop_;
};

TEST(Benchmark, StopEndsTheRunAtAFrameBoundaryWithWhatItMeasured) {
  SyntheticOptions o;
  o.frames = 20;
  SyntheticSequence seq(o);
  std::atomic<bool> stop{false};
  StopAtFrame reader(seq, 9, &stop);
  Tracker tracker(LoadPipelineConfig("orb").tracker, seq.camera());
  BenchmarkOptions options;
  options.frames = 15;
  options.warmup_frames = 2;
  options.rss_every = 4;
  options.progress = false;
  options.stop = &stop;
  const BenchmarkResult r = RunBenchmark(reader, tracker, options);
  // Frame 9 was read and tracked (the flag is looked at between frames), then the run stopped.
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.frames, 9 - 2);
  EXPECT_EQ(r.timings.Summary("total").count, 9 - 2);
  ASSERT_FALSE(r.memory.empty());
  EXPECT_EQ(r.memory.back().frame, 9);  // the last sample is taken at the stop too
  const std::string json = BenchmarkJson(r);
  EXPECT_NE(json.find("\"interrupted\":true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"frames\":7"), std::string::npos) << json;
  EXPECT_NE(BenchmarkText(r).find("interrupted"), std::string::npos);
  // Without a stop the same run measures every frame and says it was not interrupted.
  SyntheticSequence again(o);
  Tracker fresh(LoadPipelineConfig("orb").tracker, again.camera());
  options.stop = nullptr;
  const BenchmarkResult full = RunBenchmark(again, fresh, options);
  EXPECT_FALSE(full.interrupted);
  EXPECT_EQ(full.frames, 15);
  EXPECT_NE(BenchmarkJson(full).find("\"interrupted\":false"), std::string::npos);
}

TEST(BenchmarkMemory, ParsesProcStatusAndNamesTheSourceOnBadInput) {
  const MemoryUsage m =
      ParseProcStatus("Name:\tmmvo\nVmHWM:\t  204800 kB\nVmRSS:\t  102400 kB\nThreads: 3\n", "status");
  EXPECT_DOUBLE_EQ(m.rss_mb, 100.0);
  EXPECT_DOUBLE_EQ(m.hwm_mb, 200.0);
  try {
    ParseProcStatus("Name:\tmmvo\nVmHWM:\t 1 kB\n", "/proc/self/status");
    FAIL() << "expected an IoError";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/proc/self/status"), std::string::npos) << what;
    EXPECT_NE(what.find("VmRSS"), std::string::npos) << what;
  }
}

TEST(BenchmarkMemory, SamplesTheFirstEveryNthAndTheLastFrame) {
  SyntheticOptions o;
  o.frames = 12;
  SyntheticSequence seq(o);
  Tracker tracker(LoadPipelineConfig("orb").tracker, seq.camera());
  BenchmarkOptions options;
  options.frames = 10;
  options.warmup_frames = 2;
  options.rss_every = 5;
  options.progress = false;
  const BenchmarkResult r = RunBenchmark(seq, tracker, options);
  std::vector<int> frames;
  for (const auto& s : r.memory) {
    frames.push_back(s.frame);
    EXPECT_GT(s.usage.rss_mb, 10.0);  // a process with OpenCV loaded
    EXPECT_GE(s.usage.hwm_mb, s.usage.rss_mb);
  }
  EXPECT_EQ(frames, (std::vector<int>{1, 5, 10, 12}));
  EXPECT_NE(BenchmarkJson(r).find("\"peak_rss_mb\""), std::string::npos);
}

}  // namespace
}  // namespace mmvo

namespace mmvo {
namespace {

// The long-run growth figures: the first and last `window` frames of the tracker's time without
// inline BA, the window shrunk to the run.
TEST(TrackerGrowth, FirstAndLastWindows) {
  BenchmarkResult r;
  for (int k = 1; k <= 10; ++k) r.tracker_ms.push_back(k);
  r.growth_window = 3;
  GrowthWindows g = TrackerGrowth(r);
  EXPECT_EQ(g.window, 3);
  EXPECT_DOUBLE_EQ(g.first.mean_ms, 2.0);
  EXPECT_DOUBLE_EQ(g.last.mean_ms, 9.0);
  EXPECT_DOUBLE_EQ(g.all.mean_ms, 5.5);
  r.growth_window = 1000;
  g = TrackerGrowth(r);
  EXPECT_EQ(g.window, 10);
  EXPECT_DOUBLE_EQ(g.first.mean_ms, g.last.mean_ms);
  EXPECT_NE(BenchmarkJson(r).find("\"tracker_without_ba\""), std::string::npos);
  EXPECT_EQ(TrackerGrowth(BenchmarkResult{}).window, 0);
}

// mmvo_bench --loops (apps/looped_sequence.h): K passes of a recorded folder, time increasing.
TEST(LoopedSequence, PlaysTheFolderAgainWithShiftedStamps) {
  SyntheticOptions o;
  o.frames = 8;
  SyntheticSequence synth(o);
  const std::string dir = test::MakeTempDir("looped");
  WriteTumRgbd(synth, dir);
  const auto open = [&] { return OpenSequence(dir, DatasetOptions{}, 5000.0); };
  const std::unique_ptr<SequenceReader> once = open();
  mmvo_cli::LoopedSequence looped(open, 3);
  EXPECT_EQ(looped.NumFrames(), 3 * once->NumFrames());
  EXPECT_EQ(looped.Imu().size(), 3 * once->Imu().size());
  EXPECT_EQ(looped.GroundTruth().size(), 3 * once->GroundTruth().size());
  RgbdFrame f;
  std::vector<double> t;
  int index = 0;
  while (looped.Next(&f).status == ReadStatus::kOk) {
    EXPECT_EQ(f.index, index++);
    EXPECT_FALSE(f.color.empty());
    t.push_back(f.timestamp_s);
  }
  ASSERT_EQ(static_cast<int>(t.size()), looped.NumFrames());
  EXPECT_EQ(t, looped.FrameTimestamps());
  for (size_t k = 1; k < t.size(); ++k) EXPECT_GT(t[k], t[k - 1]) << "frame " << k;
  for (size_t k = 1; k < looped.Imu().size(); ++k) {
    EXPECT_GT(looped.Imu()[k].timestamp_s, looped.Imu()[k - 1].timestamp_s) << "sample " << k;
  }
}

// mmvo_bench --loops K --bounce: forward, backward, forward; no frame twice at a turn, stamps at
// the recorded intervals, the IMU's rate negated backward, ground truth where the camera was.
TEST(BouncedSequence, PlaysForwardAndBackWithoutAJump) {
  SyntheticOptions o;
  o.frames = 6;
  SyntheticSequence synth(o);
  const std::string dir = test::MakeTempDir("bounced");
  WriteTumRgbd(synth, dir);
  const std::unique_ptr<SequenceReader> once = OpenSequence(dir, DatasetOptions{}, 5000.0);
  const std::vector<double> t = once->FrameTimestamps();
  const ImuSamples imu = once->Imu();
  const Trajectory gt = once->GroundTruth();
  ASSERT_EQ(t.size(), 6u);
  ASSERT_FALSE(imu.empty());
  mmvo_cli::BouncedSequence bounced(OpenSequence(dir, DatasetOptions{}, 5000.0), 3);
  EXPECT_EQ(bounced.NumFrames(), 6 + 2 * 5);
  // The colour image of each frame: 0..5, 4..0, 1..5.
  std::vector<cv::Mat> images;
  std::unique_ptr<SequenceReader> again = OpenSequence(dir, DatasetOptions{}, 5000.0);
  RgbdFrame f;
  while (again->Next(&f).status == ReadStatus::kOk) images.push_back(f.color.clone());
  const std::vector<int> expected = {0, 1, 2, 3, 4, 5, 4, 3, 2, 1, 0, 1, 2, 3, 4, 5};
  std::vector<double> stamps;
  int k = 0;
  while (bounced.Next(&f).status == ReadStatus::kOk) {
    ASSERT_LT(k, static_cast<int>(expected.size()));
    EXPECT_EQ(f.index, k);
    EXPECT_EQ(cv::norm(f.color, images[expected[k]], cv::NORM_INF), 0.0) << "frame " << k;
    stamps.push_back(f.timestamp_s);
    ++k;
  }
  ASSERT_EQ(k, 16);
  EXPECT_EQ(stamps, bounced.FrameTimestamps());
  // Intervals: forward as recorded, backward mirrored.
  for (int j = 1; j < 16; ++j) {
    const int a = expected[j - 1], b = expected[j];
    EXPECT_NEAR(stamps[j] - stamps[j - 1], std::abs(t[b] - t[a]), 1e-9) << "frame " << j;
  }
  // IMU: increasing stamps; in the backward pass the gyro's rate is the negated recorded one.
  const ImuSamples& played = bounced.Imu();
  for (size_t j = 1; j < played.size(); ++j) EXPECT_GT(played[j].timestamp_s, played[j - 1].timestamp_s);
  const double turn = stamps[5], back = stamps[10];
  int checked = 0;
  for (const ImuSample& m : played) {
    if (m.timestamp_s <= turn + 1e-6 || m.timestamp_s >= back - 1e-6) continue;
    const double recorded = 2.0 * t[5] - (m.timestamp_s - 0.0);  // pass 1: s = 2 t1 - t
    for (const ImuSample& r : imu) {
      if (std::abs(r.timestamp_s - recorded) > 1e-9) continue;
      EXPECT_EQ(m.gyro_rad_s, -r.gyro_rad_s);
      EXPECT_EQ(m.accel_m_s2, r.accel_m_s2);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
  // Ground truth: at a backward frame the pose of the frame it replays.
  const Trajectory& played_gt = bounced.GroundTruth();
  for (size_t j = 1; j < played_gt.size(); ++j) EXPECT_GT(played_gt[j].timestamp_s, played_gt[j - 1].timestamp_s);
  int poses = 0;
  for (const StampedPose& p : played_gt) {
    if (std::abs(p.timestamp_s - stamps[7]) > 1e-9) continue;  // frame 7 replays frame 3
    for (const StampedPose& r : gt) {
      if (std::abs(r.timestamp_s - t[3]) > 1e-9) continue;
      EXPECT_TRUE(p.T_world_cam.isApprox(r.T_world_cam));
      ++poses;
    }
  }
  EXPECT_EQ(poses, 1);
}

}  // namespace
}  // namespace mmvo
