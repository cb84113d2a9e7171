#include "mmvo/synth/synthetic_options.h"

#include <gtest/gtest.h>

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SyntheticOptions, ParsesFrameListsWithRanges) {
  EXPECT_EQ(ParseFrameList({"50-52", "120", " 7 ", "51", "3 - 4"}, "k"), (std::vector<int>{3, 4, 7, 50, 51, 52, 120}));
  EXPECT_TRUE(ParseFrameList({}, "k").empty());
}

TEST(SyntheticOptions, BadFrameListItemsNameKeyAndItem) {
  for (const std::string bad : {"abc", "5-", "-3", "7-5", "1.5", "2-x", ""}) {
    const std::string what = ErrorOf([&] { ParseFrameList({"1", bad}, "synthetic.black_frames"); });
    EXPECT_NE(what.find("synthetic.black_frames: item 2 '" + bad + "'"), std::string::npos)
        << "'" << bad << "': " << what;
  }
  EXPECT_NE(ErrorOf([] { ParseFrameList({"7-5"}, "k"); }).find("decreasing"), std::string::npos);
}

TEST(SyntheticOptions, ValidateChecksListsAgainstTheFrameCount) {
  SyntheticOptions o;
  o.frames = 100;
  o.black_frames = {"10", "98-100"};
  std::string what = ErrorOf([&] { o.Validate(); });
  EXPECT_NE(what.find("synthetic.black_frames: frame 100 is beyond the last frame (99)"), std::string::npos) << what;
  o.black_frames = {"10", "x"};
  EXPECT_NE(ErrorOf([&] { o.Validate(); }).find("synthetic.black_frames: item 2 'x'"), std::string::npos);
  o.black_frames = {};
  o.exposure_jumps.frames = {"200"};
  EXPECT_NE(ErrorOf([&] { o.Validate(); }).find("synthetic.exposure_jumps.frames"), std::string::npos);
  o.exposure_jumps.frames = {};
  o.motion_blur.enabled = true;
  o.motion_blur.exposure_s = 0.05;  // longer than 1/30 s
  EXPECT_NE(ErrorOf([&] { o.Validate(); }).find("motion_blur.exposure_s"), std::string::npos);
  o.motion_blur.exposure_s = 0.02;
  EXPECT_NO_THROW(o.Validate());
  o.readout_ms = 40.0;  // a rolling shutter slower than the frame period (33 ms)
  EXPECT_NE(ErrorOf([&] { o.Validate(); }).find("synthetic.readout_ms"), std::string::npos);
  o.readout_ms = -1.0;
  EXPECT_NE(ErrorOf([&] { o.Validate(); }).find("synthetic.readout_ms"), std::string::npos);
  o.readout_ms = 30.0;
  EXPECT_NO_THROW(o.Validate());
}

TEST(SyntheticOptions, LoadsFromYamlAndRejectsUnknownKeys) {
  SyntheticOptions o;
  ApplyYamlText(R"(synthetic:
  frames: 40
  fps: 15
  seed: 9
  trajectory: {type: planar, speed_scale: 0.5}
  sensor: {noise: false, max_range_m: 4.5}
  motion_blur: {enabled: true, exposure_s: 0.01, samples: 3}
  exposure_jumps: {frames: ["10-12"], gain: 0.5}
  black_frames: [20, "30-31"]
  imu: {rate_hz: 400, noise: false}
)",
                "synth.yaml", VisitOf(&o), "synthetic");
  EXPECT_EQ(o.frames, 40);
  EXPECT_EQ(o.fps, 15.0);
  EXPECT_EQ(o.trajectory.type, "planar");
  EXPECT_EQ(o.trajectory.speed_scale, 0.5);
  EXPECT_FALSE(o.sensor.noise);
  EXPECT_EQ(o.sensor.max_range_m, 4.5);
  EXPECT_EQ(o.motion_blur.samples, 3);
  EXPECT_EQ(o.exposure_jumps.gain, 0.5);
  EXPECT_EQ(ParseFrameList(o.black_frames, "k"), (std::vector<int>{20, 30, 31}));
  EXPECT_EQ(o.imu.rate_hz, 400.0);
  EXPECT_NO_THROW(o.Validate());

  const std::string what =
      ErrorOf([&] { ApplyYamlText("synthetic:\n  sensor: {noize: true}\n", "synth.yaml", VisitOf(&o), "synthetic"); });
  EXPECT_NE(what.find("synth.yaml: unknown key 'synthetic.sensor.noize'"), std::string::npos) << what;
  EXPECT_NE(ErrorOf([&] {
              ApplyYamlText("synthetic:\n  fps: 0\n", "s.yaml", VisitOf(&o), "synthetic");
            }).find("synthetic.fps"),
            std::string::npos);
}

TEST(SyntheticOptions, FrameTimestampsAreMicrosecondRounded) {
  SyntheticOptions o;
  EXPECT_DOUBLE_EQ(o.FrameTimestamp(0), 1000.0);
  EXPECT_NEAR(o.FrameTimestamp(1), 1000.033333, 1e-9);
  EXPECT_NEAR(o.FrameTimestamp(2), 1000.066667, 1e-9);
  EXPECT_NEAR(o.FrameTimestamp(300), 1010.0, 1e-9);
  o.fps = 15.0;
  EXPECT_NEAR(o.FrameTimestamp(1), 1000.066667, 1e-9);
}

}  // namespace
}  // namespace mmvo
