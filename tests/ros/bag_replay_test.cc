// The same synthetic sequence written as a rosbag and as an IndoorMCD folder (millimetre depth,
// nanosecond stamps, the same IMU samples) replays to the identical trajectory and per-frame
// states, through the same session code the tools use (camera from camera_info for the bag, from
// camera.yaml for the folder).
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/pipeline/session.h"
#include "mmvo/synth/sequence_writer.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"
#include "mmvo_ros/bag_sequence.h"
#include "mmvo_ros/bag_writer.h"

namespace mmvo_ros {
namespace {

// The pose lines of a TUM trajectory file (the header names the sequence, which differs).
std::string PoseLines(const std::string& path) {
  std::istringstream in(mmvo::test::ReadFile(path));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("# mmvo_replay", 0) == 0) continue;
    out += line + "\n";
  }
  return out;
}

std::string Replay(const std::string& sequence, const mmvo::SequenceOpener& opener, const std::string& out_dir,
                   mmvo::ReplaySummary* summary) {
  mmvo::TrackingSession session = mmvo::OpenTrackingSession(sequence, "full_map", "", {}, opener);
  mmvo::Tracker tracker(session.config.tracker, session.camera);
  mmvo::ReplayOptions options;
  options.trajectory_path = out_dir + "/trajectory.txt";
  options.progress = false;
  *summary = mmvo::RunReplay(*session.reader, tracker, options);
  return options.trajectory_path;
}

TEST(BagReplay, BagAndFolderOfTheSameSequenceGiveTheIdenticalTrajectory) {
  mmvo::SyntheticOptions o;
  ApplyRosbagDefaults(&o);  // 30 Hz, millimetre depth: the IndoorMCD writer keeps both
  o.frames = 45;
  const std::string dir = mmvo::test::MakeTempDir("ros_bag_replay");
  const std::string bag = dir + "/handheld.bag";
  {
    mmvo::SyntheticSequence sequence(o);
    WriteRosbag(sequence, bag);
  }
  {
    mmvo::SyntheticSequence sequence(o);
    mmvo::WriteIndoorMcd(sequence, dir + "/handheld");
  }
  mmvo::ReplaySummary from_bag, from_folder;
  const mmvo::SequenceOpener opener = [&](const mmvo::DatasetOptions& d) {
    return OpenBagSequence(bag, BagTopics{}, d);
  };
  const std::string a = Replay(bag, opener, mmvo::test::MakeTempDir("ros_bag_replay_a"), &from_bag);
  const std::string b = Replay(dir + "/handheld", {}, mmvo::test::MakeTempDir("ros_bag_replay_b"), &from_folder);

  EXPECT_EQ(from_bag.frames, 45);
  EXPECT_EQ(from_bag.tracked_frames, from_folder.tracked_frames);
  EXPECT_EQ(from_bag.keyframes, from_folder.keyframes);
  EXPECT_EQ(from_bag.imu_prior_frames, from_folder.imu_prior_frames);
  EXPECT_GT(from_bag.imu_prior_frames, 0);  // the bag's IMU reached the tracker
  const std::string poses = PoseLines(a);
  EXPECT_GT(std::count(poses.begin(), poses.end(), '\n'), 45);
  EXPECT_EQ(poses, PoseLines(b));
}

TEST(BagReplay, ABagWithoutCameraInfoNeedsACamera) {
  mmvo::SyntheticOptions o;
  ApplyRosbagDefaults(&o);
  o.frames = 2;
  const std::string bag = mmvo::test::MakeTempDir("ros_bag_nocam") + "/no_info.bag";
  BagWriteOptions w;
  w.topics.info = "";
  {
    mmvo::SyntheticSequence sequence(o);
    WriteRosbag(sequence, bag, w);
  }
  const mmvo::SequenceOpener opener = [&](const mmvo::DatasetOptions& d) {
    return OpenBagSequence(bag, BagTopics{}, d);
  };
  try {
    mmvo::OpenTrackingSession(bag, "full_map", "", {}, opener);
    FAIL() << "expected a ConfigError";
  } catch (const mmvo::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("carries no calibration"), std::string::npos) << e.what();
  }
  // A camera file makes it usable.
  const mmvo::TrackingSession s = mmvo::OpenTrackingSession(bag, "full_map", "tum_fr1", {}, opener);
  EXPECT_EQ(s.reader->NumFrames(), 2);
}

}  // namespace
}  // namespace mmvo_ros
