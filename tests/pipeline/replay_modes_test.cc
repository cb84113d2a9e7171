// The replay modes: pipelined gives the sequential poses bit for bit; realtime accounts for every
// frame (processed + dropped) and reports latency; errors on the reading / extraction threads reach
// the caller as the same exception, in frame order, with the outputs so far intact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/io/dataset.h"
#include "mmvo/io/trajectory_io.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/synth/sequence_writer.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"
#include "pipeline/frame_pipeline.h"

namespace mmvo {
namespace {

std::string ReadAll(const std::string& path) { return test::ReadFile(path); }

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

// The per-frame columns that do not depend on timing: index .. line_matches (16 columns).
std::vector<std::string> Deterministic(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) {
    std::string s;
    for (size_t i = 0; i < std::min<size_t>(16, r.size()); ++i) s += r[i] + ",";
    out.push_back(s);
  }
  return out;
}

SyntheticOptions Handheld(int frames) {
  SyntheticOptions o;
  o.frames = frames;
  return o;
}

struct ReplayRun {
  ReplaySummary summary;
  std::string trajectory, frames, json;
};

ReplayRun Replay(SequenceReader& reader, const PinholeCamera& camera, const std::string& config, ReplayMode mode,
                 const std::string& tag, double speed = 1.0) {
  const std::string dir = test::MakeTempDir(tag);
  ReplayRun run{ReplaySummary{}, dir + "/traj.txt", dir + "/frames.csv", dir + "/stats.json"};
  Tracker tracker(LoadPipelineConfig(config).tracker, camera);
  ReplayOptions options;
  options.trajectory_path = run.trajectory;
  options.frames_path = run.frames;
  options.json_path = run.json;
  options.progress = false;
  options.config_name = config;
  options.mode = mode;
  options.realtime_speed = speed;
  run.summary = RunReplay(reader, tracker, options);
  return run;
}

// The multi-detector `mf` configuration (ORB + GFTT + CenSurE + LSD, detectors in parallel): the
// most state Prepare and Track keep apart.
TEST(ReplayModes, PipelinedWritesTheSequentialTrajectoryByteForByte) {
  SyntheticSequence a(Handheld(80)), b(Handheld(80));
  const ReplayRun seq = Replay(a, a.camera(), "mf", ReplayMode::kSequential, "modes-seq");
  const ReplayRun pip = Replay(b, b.camera(), "mf", ReplayMode::kPipelined, "modes-pip");
  EXPECT_EQ(seq.summary.frames, 80);
  EXPECT_EQ(pip.summary.frames, 80);
  EXPECT_GE(seq.summary.tracked_frames, 75);  // a tracked run, so the comparison means something
  EXPECT_GE(seq.summary.keyframes, 2);
  EXPECT_EQ(pip.summary.tracked_frames, seq.summary.tracked_frames);
  EXPECT_EQ(pip.summary.keyframes, seq.summary.keyframes);
  EXPECT_EQ(pip.summary.mode, "pipelined");
  EXPECT_EQ(pip.summary.dropped_frames, 0);
  const std::string traj = ReadAll(seq.trajectory);
  EXPECT_EQ(ReadTumTrajectory(seq.trajectory).size(),
            static_cast<size_t>(seq.summary.tracked_frames + seq.summary.predicted_frames));
  EXPECT_EQ(ReadAll(pip.trajectory), traj);
  const auto seq_rows = ReadCsv(seq.frames), pip_rows = ReadCsv(pip.frames);
  ASSERT_EQ(seq_rows.size(), 80u);
  EXPECT_EQ(Deterministic(pip_rows), Deterministic(seq_rows));
  EXPECT_NE(ReadAll(pip.json).find("\"mode\":\"pipelined\""), std::string::npos);
  EXPECT_NE(ReadAll(pip.json).find("\"dropped_frames\":0"), std::string::npos);
}

// Below the text files' 7 digits: the FrameResults themselves, through the internal frame source.
TEST(ReplayModes, PipelinedSourceGivesBitIdenticalFrameResults) {
  const TrackerOptions options = LoadPipelineConfig("mf").tracker;
  std::vector<FrameResult> results[2];
  for (int k = 0; k < 2; ++k) {
    SyntheticSequence seq(Handheld(40));
    Tracker tracker(options, seq.camera());
    ReplayOptions ro;
    ro.trajectory_path = "unused";
    ro.mode = k == 0 ? ReplayMode::kSequential : ReplayMode::kPipelined;
    auto source = MakeFrameSource(ro, seq, tracker, 40);
    ReplayItem item;
    while (source->Next(&item)) {
      ASSERT_EQ(item.kind, ReplayItem::Kind::kFrame);
      results[k].push_back(tracker.Track(std::move(item.prepared)));
    }
  }
  ASSERT_EQ(results[0].size(), 40u);
  ASSERT_EQ(results[1].size(), 40u);
  for (size_t i = 0; i < 40; ++i) {
    const FrameResult &s = results[0][i], &p = results[1][i];
    EXPECT_EQ(p.frame_index, s.frame_index);
    EXPECT_EQ(p.state, s.state) << "frame " << i;
    EXPECT_EQ(p.keyframe_index, s.keyframe_index) << "frame " << i;
    EXPECT_EQ(p.num_features, s.num_features) << "frame " << i;
    EXPECT_EQ(p.num_inliers, s.num_inliers) << "frame " << i;
    EXPECT_TRUE(p.T_origin_cam.matrix() == s.T_origin_cam.matrix()) << "frame " << i;  // exact, not near
  }
}

// 30 frames at 30 Hz played at 0.2x (6.7 frames/s): whatever the machine's load, every frame is
// accounted for. Only what cannot be flaky is asserted (no claim that nothing is dropped).
TEST(ReplayModes, RealtimeAccountsForEveryFrameAndReportsLatency) {
  SyntheticSequence seq(Handheld(30));
  const std::vector<double> stamps = seq.FrameTimestamps();
  Stopwatch wall;
  const ReplayRun rt = Replay(seq, seq.camera(), "orb", ReplayMode::kRealtime, "modes-rt", 0.2);
  const double wall_s = wall.ElapsedMs() / 1000.0;
  const ReplaySummary& s = rt.summary;
  EXPECT_EQ(s.mode, "realtime");
  EXPECT_EQ(s.frames + s.dropped_frames, 30);
  EXPECT_GE(s.frames, 1);
  EXPECT_EQ(s.corrupt_frames, 0);
  // Frames arrive over (29 / 30 s) / 0.2 = 4.83 s: the replay cannot be faster than its camera.
  EXPECT_GE(wall_s, 4.8);
  const TimingSummary latency = s.latency.Summary("latency");
  std::printf("realtime 0.2x, orb, 30 frames: %d processed, %d dropped, latency mean %.1f ms, max %.1f ms\n", s.frames,
              s.dropped_frames, latency.mean_ms, latency.max_ms);
  EXPECT_EQ(latency.count, s.frames);
  EXPECT_GT(latency.mean_ms, 0.0);
  EXPECT_GE(latency.max_ms, latency.p95_ms);

  const std::string json = ReadAll(rt.json);
  for (const std::string& key :
       {std::string("\"mode\":\"realtime\""), "\"dropped_frames\":" + std::to_string(s.dropped_frames),
        std::string("\"latency\":{\"mean_ms\":"), std::string("\"p95_ms\":"),
        std::string("\"frames\":") + std::to_string(s.frames)}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }

  // Every frame is in the report, in order, tracked or `dropped`; only processed frames have poses.
  const auto rows = ReadCsv(rt.frames);
  ASSERT_EQ(rows.size(), 30u);
  std::set<std::string> dropped_stamps;
  int dropped_rows = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    ASSERT_GE(rows[i].size(), 3u);
    EXPECT_EQ(rows[i][0], std::to_string(i));
    if (rows[i][2] == "dropped") {
      ++dropped_rows;
      dropped_stamps.insert(rows[i][1]);
      EXPECT_EQ(rows[i].size(), 25u);  // all columns present, the measured ones empty
      EXPECT_EQ(rows[i][9], "");       // features
    }
  }
  EXPECT_EQ(dropped_rows, s.dropped_frames);
  const Trajectory traj = ReadTumTrajectory(rt.trajectory);
  EXPECT_EQ(traj.size(), static_cast<size_t>(s.tracked_frames + s.predicted_frames));
  for (const auto& pose : traj) {
    char stamp[32];
    std::snprintf(stamp, sizeof(stamp), "%.6f", pose.timestamp_s);
    EXPECT_EQ(dropped_stamps.count(stamp), 0u) << "a dropped frame has a pose: " << stamp;
    EXPECT_TRUE(
        std::any_of(stamps.begin(), stamps.end(), [&](double t) { return std::abs(t - pose.timestamp_s) < 1e-6; }));
  }
  // Nothing dropped (the usual case at 0.2x): then the frames are the sequence's and so are the poses.
  if (s.dropped_frames == 0) {
    SyntheticSequence again(Handheld(30));
    const ReplayRun seq = Replay(again, again.camera(), "orb", ReplayMode::kSequential, "modes-rt-seq");
    EXPECT_EQ(ReadAll(rt.trajectory), ReadAll(seq.trajectory));
  }
}

// A TUM-layout copy of a synthetic sequence whose frame 20 has a truncated colour PNG.
class ModesCorruptFrame : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::MakeTempDir("modes-corrupt") + "/seq";
    SyntheticSequence seq(Handheld(40));
    WriteTumRgbd(seq, dir_);
    std::vector<std::string> rgb;
    for (const auto& e : std::filesystem::directory_iterator(dir_ + "/rgb")) rgb.push_back(e.path().string());
    std::sort(rgb.begin(), rgb.end());
    std::filesystem::resize_file(rgb[20], std::filesystem::file_size(rgb[20]) / 2);
    corrupt_ = std::filesystem::path(rgb[20]).filename().string();
  }

  // Runs with stop_on_corrupt; returns the error message (fails the test when nothing is thrown).
  std::string RunStopping(ReplayMode mode, ReplayOptions* options) {
    auto reader = OpenSequence(dir_, DatasetOptions{}, 5000.0);
    const std::string out = test::MakeTempDir("modes-stop");
    Tracker tracker(LoadPipelineConfig("orb").tracker, SyntheticCamera());
    options->trajectory_path = out + "/traj.txt";
    options->frames_path = out + "/frames.csv";
    options->json_path = out + "/stats.json";
    options->progress = false;
    options->stop_on_corrupt = true;
    options->mode = mode;
    try {
      RunReplay(*reader, tracker, *options);
    } catch (const FrameError& e) {
      return e.what();
    }
    ADD_FAILURE() << "expected a FrameError in mode " << ToString(mode);
    return "";
  }

  std::string dir_, corrupt_;
};

TEST_F(ModesCorruptFrame, PipelinedStopPropagatesFrameErrorAndKeepsTheTrajectory) {
  ReplayOptions options;
  const std::string error = RunStopping(ReplayMode::kPipelined, &options);
  EXPECT_NE(error.find(corrupt_), std::string::npos) << error;
  EXPECT_NE(error.find("stopping"), std::string::npos) << error;
  // Frames 0-19 tracked and written, nothing after the corrupt frame although the reader thread
  // had read ahead.
  const Trajectory traj = ReadTumTrajectory(options.trajectory_path);
  ASSERT_EQ(traj.size(), 20u);
  const auto rows = ReadCsv(options.frames_path);
  ASSERT_EQ(rows.size(), 21u);
  EXPECT_EQ(rows[20][2], "corrupt");
  EXPECT_NE(ReadAll(options.trajectory_path).find("# corrupt frame 20: "), std::string::npos);
  EXPECT_NE(ReadAll(options.json_path).find("\"frames\":20"), std::string::npos);
}

TEST_F(ModesCorruptFrame, RealtimeStopPropagatesFrameError) {
  ReplayOptions options;
  options.realtime_speed = 4.0;  // 40 frames in 0.33 s: drops likely, the error must still come
  const std::string error = RunStopping(ReplayMode::kRealtime, &options);
  EXPECT_NE(error.find(corrupt_), std::string::npos) << error;
  const auto rows = ReadCsv(options.frames_path);
  ASSERT_EQ(rows.size(), 21u);  // frames 0-19 processed or dropped, then the corrupt one
  EXPECT_EQ(rows[20][2], "corrupt");
  EXPECT_LE(ReadTumTrajectory(options.trajectory_path).size(), 20u);
}

TEST_F(ModesCorruptFrame, PipelinedSkipMatchesSequential) {
  std::string traj[2];
  for (int k = 0; k < 2; ++k) {
    auto reader = OpenSequence(dir_, DatasetOptions{}, 5000.0);
    const ReplayRun run = Replay(*reader, SyntheticCamera(), "orb",
                                 k == 0 ? ReplayMode::kSequential : ReplayMode::kPipelined, "modes-skip");
    EXPECT_EQ(run.summary.corrupt_frames, 1);
    EXPECT_EQ(run.summary.frames, 39);
    traj[k] = ReadAll(run.trajectory);
  }
  EXPECT_NE(traj[0].find("# corrupt frame 20: "), std::string::npos);
  EXPECT_EQ(traj[1], traj[0]);
}

// A reader that fails (not a corrupt frame: the sequence itself) at a given position.
class FailingReader : public SequenceReader {
 public:
  FailingReader(int frames, int fail_at) : seq_(Handheld(frames)), fail_at_(fail_at) {}
  std::string Name() const override { return "failing"; }
  int NumFrames() const override { return seq_.NumFrames(); }
  ReadResult Next(RgbdFrame* frame) override {
    if (read_++ == fail_at_) throw IoError("failing/rgb.txt", 7, "storage went away");
    return seq_.Next(frame);
  }
  const Trajectory& GroundTruth() const override { return seq_.GroundTruth(); }
  const ImuSamples& Imu() const override { return seq_.Imu(); }
  std::vector<double> FrameTimestamps() const override { return seq_.FrameTimestamps(); }

 private:
  SyntheticSequence seq_;
  int fail_at_;
  int read_ = 0;
};

TEST(ReplayModes, ReaderErrorOnTheReaderThreadReachesTheCallerInOrder) {
  for (ReplayMode mode : {ReplayMode::kSequential, ReplayMode::kPipelined, ReplayMode::kRealtime}) {
    FailingReader reader(30, 12);
    const std::string out = test::MakeTempDir("modes-ioerror");
    Tracker tracker(LoadPipelineConfig("orb").tracker, SyntheticCamera());
    ReplayOptions options;
    options.trajectory_path = out + "/traj.txt";
    options.frames_path = out + "/frames.csv";
    options.progress = false;
    options.mode = mode;
    options.realtime_speed = 0.5;
    try {
      RunReplay(reader, tracker, options);
      ADD_FAILURE() << "expected an IoError in mode " << ToString(mode);
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("failing/rgb.txt:7: storage went away"), std::string::npos) << e.what();
    }
    // Every frame read before the failure went through (processed or, realtime, dropped).
    EXPECT_EQ(ReadCsv(options.frames_path).size(), 12u) << ToString(mode);
    if (mode != ReplayMode::kRealtime) {
      EXPECT_EQ(ReadTumTrajectory(options.trajectory_path).size(), 12u);
    }
  }
}

TEST(ReplayModes, InvalidFrameOnTheExtractionThreadIsInvalidInput) {
  CameraOptions small;
  small.width = 320;
  small.height = 240;
  small.cx = 159.5;
  small.cy = 119.5;
  for (ReplayMode mode : {ReplayMode::kPipelined, ReplayMode::kRealtime}) {
    SyntheticSequence seq(Handheld(10));
    const std::string out = test::MakeTempDir("modes-invalid");
    Tracker tracker(LoadPipelineConfig("orb").tracker, PinholeCamera(small));
    ReplayOptions options;
    options.trajectory_path = out + "/traj.txt";
    options.progress = false;
    options.mode = mode;
    try {
      RunReplay(seq, tracker, options);
      ADD_FAILURE() << "expected InvalidInput in mode " << ToString(mode);
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("is 640x480, the camera is 320x240"), std::string::npos) << e.what();
    }
  }
}

TEST(ReplayModes, OptionsAreValidated) {
  ReplayOptions o;
  o.trajectory_path = "t.txt";
  o.realtime_speed = 0.0;
  try {
    o.Validate();
    FAIL() << "speed 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("replay.realtime_speed"), std::string::npos) << e.what();
  }
  o.realtime_speed = 1.0;
  o.realtime_read_ahead = 0;
  EXPECT_THROW(o.Validate(), ConfigError);
  o.realtime_read_ahead = 1;
  for (const int nice : {-1, 20}) {
    o.realtime_decoder_nice = nice;
    try {
      o.Validate();
      FAIL() << "decoder niceness " << nice << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("replay.realtime_decoder_nice"), std::string::npos) << e.what();
    }
  }
  o.realtime_decoder_nice = 0;
  EXPECT_NO_THROW(o.Validate());
  EXPECT_EQ(ParseReplayMode("pipelined"), ReplayMode::kPipelined);
  EXPECT_EQ(ParseReplayMode("realtime"), ReplayMode::kRealtime);
  try {
    ParseReplayMode("fast");
    FAIL() << "mode 'fast' accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("replay.mode: unknown mode 'fast'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mmvo
