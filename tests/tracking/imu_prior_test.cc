// The gravity alignment of a new origin's output (OutputAlignment): its warning names the cause the
// user can act on.
#include "tracking/imu_prior.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include <memory>
#include <sstream>
#include <string>

namespace mmvo {
namespace {

// A logger that writes into `text`.
std::shared_ptr<spdlog::logger> CaptureLogger(std::ostringstream* text) {
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_st>(*text);
  auto log = std::make_shared<spdlog::logger>("imu_prior_test", sink);
  log->set_level(spdlog::level::info);
  return log;
}

ImuOptions AlignedOutput() {
  ImuOptions o;
  o.gravity_aligned_output = true;
  return o;
}

// Samples at 200 Hz over [0, duration_s] of a camera at rest whose accelerometer reads `accel`.
void FeedAtRest(InertialEstimator* e, double duration_s, const Vec3& accel) {
  for (int k = 0; k * 0.005 <= duration_s; ++k) {
    ImuSample s;
    s.timestamp_s = k * 0.005;
    s.has_gyro = s.has_accel = true;
    s.accel_m_s2 = accel;
    e->AddSample(s);
  }
}

TEST(OutputAlignment, AlignsWhenTheAccelerometerCoversTheWindow) {
  const ImuOptions o = AlignedOutput();
  InertialEstimator imu(o);
  FeedAtRest(&imu, 3.0, Vec3(0.0, -9.81, 0.0));
  std::ostringstream text;
  const Isometry3 T = OutputAlignment(&imu, o, 2.5, 75, 0, CaptureLogger(&text).get());
  EXPECT_FALSE(T.isApprox(Isometry3::Identity())) << text.str();
  EXPECT_NE(text.str().find("written gravity-aligned"), std::string::npos) << text.str();
}

TEST(OutputAlignment, WithoutSamplesTheWarningSaysSo) {
  const ImuOptions o = AlignedOutput();
  InertialEstimator imu(o);
  std::ostringstream text;
  const Isometry3 T = OutputAlignment(&imu, o, 2.5, 75, 1, CaptureLogger(&text).get());
  EXPECT_TRUE(T.isApprox(Isometry3::Identity()));
  EXPECT_NE(text.str().find("origin 1 cannot be gravity-aligned: no usable accelerometer samples in the 1.00 s"),
            std::string::npos)
      << text.str();
}

TEST(OutputAlignment, AnIMUDroppedByTheCrossChecksIsNamedAsTheCause) {
  const ImuOptions o = AlignedOutput();
  InertialEstimator imu(o);
  // An accelerometer in g declared as m/s^2: the cross-checks drop the IMU.
  FeedAtRest(&imu, 3.0, Vec3(0.0, -1.0, 0.0));
  ASSERT_TRUE(imu.Status().dropped);
  std::ostringstream text;
  const Isometry3 T = OutputAlignment(&imu, o, 2.5, 75, 0, CaptureLogger(&text).get());
  EXPECT_TRUE(T.isApprox(Isometry3::Identity()));
  EXPECT_NE(text.str().find("cannot be gravity-aligned: the IMU was dropped earlier in the run ("), std::string::npos)
      << text.str();
  EXPECT_NE(text.str().find("g declared as m/s^2"), std::string::npos) << text.str();
  EXPECT_EQ(text.str().find("no usable accelerometer samples"), std::string::npos) << text.str();
}

TEST(OutputAlignment, WithoutAnIMUTheWarningNamesTheOption) {
  const ImuOptions o = AlignedOutput();
  std::ostringstream text;
  OutputAlignment(nullptr, o, 2.5, 75, 0, CaptureLogger(&text).get());
  EXPECT_NE(text.str().find("cannot be gravity-aligned: tracker.imu.enabled is false"), std::string::npos)
      << text.str();
}

TEST(OutputAlignment, OffItNeitherAlignsNorWarns) {
  ImuOptions o;
  o.gravity_aligned_output = false;
  std::ostringstream text;
  EXPECT_TRUE(OutputAlignment(nullptr, o, 2.5, 75, 0, CaptureLogger(&text).get()).isApprox(Isometry3::Identity()));
  EXPECT_EQ(text.str(), "");
}

}  // namespace
}  // namespace mmvo
