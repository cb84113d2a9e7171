#include "mmvo/eval/estimate_file.h"

#include <gtest/gtest.h>

#include "common/test_support.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

const char* kPose = " 0 0 0 0 0 0 1\n";

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = test::MakeTempDir("estimate_file") + "/" + name;
  test::WriteFile(path, text);
  return path;
}

std::string Line(double t) { return std::to_string(t) + kPose; }

void ExpectIoError(const std::string& path, const std::string& where, const std::string& what) {
  try {
    ReadEstimateTrajectory(path);
    FAIL() << "expected IoError for " << path;
  } catch (const IoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(where), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(EstimateFile, WithoutMarkersEverythingIsOriginZero) {
  const std::string path = Write("plain.txt", "# timestamp tx ty tz qx qy qz qw\n" + Line(1) + Line(2) + Line(3));
  const EstimateTrajectory est = ReadEstimateTrajectory(path);
  EXPECT_FALSE(est.has_markers);
  ASSERT_EQ(est.poses.size(), 3u);
  ASSERT_EQ(est.origins.size(), 1u);
  EXPECT_EQ(est.origins[0].origin_id, 0);
  EXPECT_EQ(est.origins[0].begin, 0);
  EXPECT_EQ(est.origins[0].end, 3);
}

TEST(EstimateFile, MarkersSplitTheTrajectoryIntoOrigins) {
  const std::string text = "# timestamp tx ty tz qx qy qz qw\n# origin 0\n" + Line(1) + Line(2) +
                           "# lost tracking\n#origin 4\n" + Line(3) + "\n# origin 7\n" + Line(4) + Line(5) + Line(6) +
                           "# origin 9\n";  // a trailing marker without poses is dropped
  const EstimateTrajectory est = ReadEstimateTrajectory(Write("markers.txt", text));
  EXPECT_TRUE(est.has_markers);
  ASSERT_EQ(est.origins.size(), 3u);
  EXPECT_EQ(est.origins[0].origin_id, 0);
  EXPECT_EQ(est.origins[0].size(), 2);
  EXPECT_EQ(est.origins[1].origin_id, 4);
  EXPECT_EQ(est.origins[1].begin, 2);
  EXPECT_EQ(est.origins[1].end, 3);
  EXPECT_EQ(est.origins[2].origin_id, 7);
  EXPECT_EQ(est.origins[2].begin, 3);
  EXPECT_EQ(est.origins[2].end, 6);
  EXPECT_DOUBLE_EQ(est.poses[3].timestamp_s, 4.0);
}

TEST(EstimateFile, PosesBeforeTheFirstMarkerAreOriginZero) {
  const EstimateTrajectory est = ReadEstimateTrajectory(Write("late.txt", Line(1) + "# origin 2\n" + Line(2)));
  ASSERT_EQ(est.origins.size(), 2u);
  EXPECT_EQ(est.origins[0].origin_id, 0);
  EXPECT_EQ(est.origins[1].origin_id, 2);
  // Two markers in a row: the second names the segment.
  const EstimateTrajectory twice = ReadEstimateTrajectory(Write("twice.txt", "# origin 1\n# origin 5\n" + Line(1)));
  ASSERT_EQ(twice.origins.size(), 1u);
  EXPECT_EQ(twice.origins[0].origin_id, 5);
}

TEST(EstimateFile, ErrorsNameFileAndLine) {
  ExpectIoError(Write("bad_marker.txt", Line(1) + "# origin x\n" + Line(2)), "bad_marker.txt:2", "origin marker");
  ExpectIoError(Write("dup.txt", "# origin 1\n" + Line(1) + "# origin 2\n" + Line(2) + "# origin 1\n" + Line(3)),
                "dup.txt:5", "origin 1 already named");
  ExpectIoError(Write("short.txt", Line(1) + "2.0 1 2 3\n"), "short.txt:2", "expected 8 fields");
  ExpectIoError(Write("back.txt", Line(2) + Line(1)), "back.txt:2", "does not increase");
  ExpectIoError(test::MakeTempDir("estimate_file") + "/missing.txt", "missing.txt", "cannot open");
}

TEST(EstimateFile, SingleOriginWrapsATrajectory) {
  Trajectory t(4);
  const EstimateTrajectory est = SingleOrigin(t);
  ASSERT_EQ(est.origins.size(), 1u);
  EXPECT_EQ(est.origins[0].size(), 4);
  EXPECT_TRUE(SingleOrigin({}).origins.empty());
}

}  // namespace
}  // namespace mmvo
