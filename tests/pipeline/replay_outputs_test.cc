// A replay's outputs: checked against its inputs and each other before anything is written, and a
// summary written through a temporary.
#include "pipeline/replay_outputs.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/tracking/tracker.h"

namespace mmvo {
namespace {

// A sequence without frames that reads `input`.
class EmptySequence final : public SequenceReader {
 public:
  explicit EmptySequence(std::string input) : input_(std::move(input)) {}
  std::string Name() const override { return "empty"; }
  int NumFrames() const override { return 0; }
  ReadResult Next(RgbdFrame*) override { return {ReadStatus::kEnd, ""}; }
  const Trajectory& GroundTruth() const override { return gt_; }
  const ImuSamples& Imu() const override { return imu_; }
  std::vector<double> FrameTimestamps() const override { return {}; }
  std::vector<std::string> InputFiles() const override { return {input_}; }

 private:
  std::string input_;
  Trajectory gt_;
  ImuSamples imu_;
};

std::string ReplayError(const ReplayOptions& options, const std::string& input) {
  EmptySequence seq(input);
  Tracker tracker(LoadPipelineConfig("orb").tracker, PinholeCamera());
  try {
    RunReplay(seq, tracker, options);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ReplayOutputs, AnOutputThatIsAnInputOrAnotherOutputWritesNothing) {
  const std::string dir = test::MakeTempDir("replay_outputs");
  const std::string input = dir + "/rgb.txt";
  test::WriteFile(input, "keep me\n");
  ReplayOptions o;
  o.progress = false;
  o.trajectory_path = dir + "/./x/../rgb.txt";
  EXPECT_NE(ReplayError(o, input).find("--out '" + o.trajectory_path + "' is the sequence's input file"),
            std::string::npos);
  o.trajectory_path = dir + "/traj.txt";
  o.json_path = dir + "/traj.txt";
  EXPECT_NE(ReplayError(o, input).find("are the same file"), std::string::npos);
  o.json_path = "";
  o.keyframes_path = dir + "/camera.yaml";
  o.inputs = {{dir + "/camera.yaml", "the camera file"}};
  EXPECT_NE(ReplayError(o, input).find("is the camera file"), std::string::npos);
  EXPECT_EQ(test::ReadFile(input), "keep me\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/traj.txt"));
}

TEST(ReplayOutputs, AFolderNameWithANewlineKeepsTheHeaderOneComment) {
  const std::string dir = test::MakeTempDir("replay_outputs");
  { ReplayOutputs out(dir + "/t.txt", dir + "/f.csv", "", "mmvo_replay seq\nname config=orb"); }
  const std::string text = test::ReadFile(dir + "/t.txt");
  EXPECT_EQ(text, "# mmvo_replay seq name config=orb\n# timestamp tx ty tz qx qy qz qw\n");
}

TEST(ReplayOutputs, AbsurdStampsGiveWholeLines) {
  const std::string dir = test::MakeTempDir("replay_outputs");
  {
    ReplayOutputs out(dir + "/t.txt", dir + "/f.csv", "", "h");
    FrameResult r;
    r.timestamp_s = 1e300;
    r.state = TrackingState::kTracking;
    r.origin_id = 0;
    r.T_origin_cam = Isometry3::Identity();
    out.Write(r);
    out.NoteDropped(1, 1e300);
  }
  const std::string traj = test::ReadFile(dir + "/t.txt");
  EXPECT_NE(traj.find(" 0.0000000 0.0000000 0.0000000 1.0000000\n"), std::string::npos) << traj.substr(0, 400);
  const std::string csv = test::ReadFile(dir + "/f.csv");
  EXPECT_NE(csv.find(",total_ms\n"), std::string::npos);
  EXPECT_NE(csv.find(",dropped,,,,"), std::string::npos);
  EXPECT_EQ(csv.back(), '\n');
}

}  // namespace
}  // namespace mmvo
