// Runs the mmvo_synth tool: exit codes, error messages and what it writes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/test_support.h"

namespace mmvo {
namespace {

struct ToolRun {
  int code = -1;
  std::string err;
};

ToolRun RunTool(const std::string& args) {
#ifndef MMVO_SYNTH_EXE
  return {};
#else
  const std::string dir = test::MakeTempDir("synth-app-log");
  const std::string cmd = std::string(MMVO_SYNTH_EXE) + " " + args + " >" + dir + "/out 2>" + dir + "/err";
  const int status = std::system(cmd.c_str());
  std::ifstream in(dir + "/err");
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
#endif
}

class MmvoSynth : public ::testing::Test {
 protected:
  void SetUp() override {
#ifndef MMVO_SYNTH_EXE
    GTEST_SKIP() << "mmvo_synth is not built (MMVO_BUILD_APPS=OFF)";
#endif
  }
};

TEST_F(MmvoSynth, BadFlagsExitWithTwoAndSayWhy) {
  const std::string out = test::MakeTempDir("synth-app-bad");
  const std::pair<std::string, std::string> cases[] = {
      {"--frames 3", "--out is required"},
      {"--out " + out + " --bogus", "not expected: --bogus"},
      {"--out " + out + " --frames abc", "--frames: expected an integer, got 'abc'"},
      {"--out " + out + " --frames", "--frames: 1 required VALUE missing"},
      {"--out " + out + " --frames 0", "synthetic.frames: must be in"},
      {"--out " + out + " --layout kitti", "--layout: unknown layout 'kitti'"},
      {"--out " + out + " --trajectory spiral", "--trajectory: expected handheld or planar"},
      {"--out " + out + " --black-frames 5-x,9", "synthetic.black_frames: item 1 '5-x'"},
      {"--out " + out + " --config " + out + "/missing.yaml", out + "/missing.yaml"},
  };
  for (const auto& [args, message] : cases) {
    const ToolRun r = RunTool(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  }
}

TEST_F(MmvoSynth, WritesIndoorMcdWithBlackFrames) {
  const std::string out = test::MakeTempDir("synth-app-mcd");
  const ToolRun r = RunTool("--out " + out + " --layout indoormcd --frames 3 --black-frames 1 --seed 4");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("wrote 3 frames"), std::string::npos) << r.err;
  // 15 Hz: frames at 1000.000000, 1000.066667, 1000.133333 s.
  const cv::Mat black = cv::imread(out + "/front/rgb/1000066667000.png", cv::IMREAD_UNCHANGED);
  const cv::Mat normal = cv::imread(out + "/front/rgb/1000133333000.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(black.empty());
  ASSERT_FALSE(normal.empty());
  EXPECT_EQ(cv::countNonZero(black.reshape(1)), 0);
  EXPECT_GT(cv::countNonZero(normal.reshape(1)), 0);
  EXPECT_TRUE(std::filesystem::exists(out + "/gt.txt"));
  EXPECT_TRUE(std::filesystem::exists(out + "/front/camera.yaml"));
  // A second run into the same folder is refused unless forced.
  const ToolRun again = RunTool("--out " + out + " --layout indoormcd --frames 3");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("is not empty"), std::string::npos) << again.err;
}

TEST_F(MmvoSynth, ConfigFileThenFlags) {
  const std::string out = test::MakeTempDir("synth-app-tum");
  test::WriteFile(out + "/synth-app.yaml",
                  "synthetic:\n  frames: 5\n  trajectory: {type: planar}\n  imu: {enabled: false}\n");
  const ToolRun r = RunTool("--out " + out + "/seq --config " + out + "/synth-app.yaml --frames 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  std::ifstream rgb(out + "/seq/rgb.txt");
  int lines = 0;
  for (std::string line; std::getline(rgb, line);) ++lines;
  EXPECT_EQ(lines, 3 + 2);                                      // the flag wins over the file
  EXPECT_FALSE(std::filesystem::exists(out + "/seq/imu.txt"));  // IMU disabled in the file
  std::ifstream options(out + "/seq/synthetic.yaml");
  std::stringstream ss;
  ss << options.rdbuf();
  EXPECT_NE(ss.str().find("type: planar"), std::string::npos) << ss.str();
}

}  // namespace
}  // namespace mmvo
