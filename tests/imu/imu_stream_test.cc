#include "mmvo/imu/imu_stream.h"

#include <gtest/gtest.h>

#include <limits>

namespace mmvo {
namespace {

ImuSample Sample(double t, const Vec3& w, const Vec3& a = Vec3(0.0, -9.81, 0.0)) {
  ImuSample s;
  s.timestamp_s = t;
  s.gyro_rad_s = w;
  s.accel_m_s2 = a;
  s.has_gyro = s.has_accel = true;
  return s;
}

TEST(ImuStream, RejectsBadSamplesAndNamesThem) {
  ImuStream stream{ImuOptions{}};
  std::string why;
  EXPECT_TRUE(stream.Add(Sample(1.0, Vec3::Zero()), &why));
  EXPECT_FALSE(stream.Add(Sample(1.0, Vec3::Zero()), &why));  // duplicate stamp
  EXPECT_NE(why.find("t=1.000000"), std::string::npos) << why;
  EXPECT_NE(why.find("not after"), std::string::npos) << why;
  EXPECT_FALSE(stream.Add(Sample(0.5, Vec3::Zero()), &why));  // backwards
  EXPECT_FALSE(stream.Add(Sample(1.1, Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0)), &why));
  EXPECT_NE(why.find("NaN"), std::string::npos) << why;
  EXPECT_FALSE(stream.Add(Sample(1.2, Vec3(0, 0, 100.0)), &why));  // a spike beyond the gyro range
  EXPECT_NE(why.find("max_gyro_rad_s"), std::string::npos) << why;
  EXPECT_FALSE(stream.Add(Sample(1.3, Vec3::Zero(), Vec3(0, 0, 1e4)), &why));
  EXPECT_NE(why.find("max_accel_m_s2"), std::string::npos) << why;
  EXPECT_TRUE(stream.Add(Sample(1.4, Vec3::Zero()), &why));
  const ImuStreamCounts& c = stream.counts();
  EXPECT_EQ(c.accepted, 2);
  EXPECT_EQ(c.rejected_order, 2);
  EXPECT_EQ(c.rejected_nonfinite, 1);
  EXPECT_EQ(c.rejected_range, 2);
}

TEST(ImuStream, IntegratesAPiecewiseLinearRateExactly) {
  // w_z(t) = t on samples every 10 ms: the rotation angle over [0.013, 0.987] is (t1^2 - t0^2) / 2,
  // exactly, because the interpolated rate is linear and each piece uses its mean.
  ImuStream stream{ImuOptions{}};
  for (int k = 0; k <= 100; ++k) ASSERT_TRUE(stream.Add(Sample(0.01 * k, Vec3(0, 0, 0.01 * k))));
  ImuPreintegration pre;
  std::string why;
  ASSERT_TRUE(stream.Integrate(0.013, 0.987, Vec3::Zero(), Vec3::Zero(), &pre, &why)) << why;
  EXPECT_NEAR(pre.dt(), 0.974, 1e-12);
  EXPECT_NEAR(LogSO3(pre.dR()).z(), 0.5 * (0.987 * 0.987 - 0.013 * 0.013), 1e-12);
}

TEST(ImuStream, RefusesIntervalsItDoesNotCover) {
  ImuOptions o;
  o.max_gap_s = 0.05;
  ImuStream stream{o};
  for (int k = 0; k <= 50; ++k) stream.Add(Sample(1.0 + 0.01 * k, Vec3::Zero()));  // 1.00 .. 1.50
  for (int k = 0; k <= 50; ++k) stream.Add(Sample(1.7 + 0.01 * k, Vec3::Zero()));  // gap 1.50 .. 1.70
  ImuPreintegration pre;
  std::string why;
  EXPECT_TRUE(stream.Integrate(1.1, 1.4, Vec3::Zero(), Vec3::Zero(), &pre, &why)) << why;
  EXPECT_FALSE(stream.Integrate(1.4, 1.8, Vec3::Zero(), Vec3::Zero(), &pre, &why));
  EXPECT_NE(why.find("1.500000 and 1.700000"), std::string::npos) << why;
  EXPECT_FALSE(stream.Integrate(0.5, 1.2, Vec3::Zero(), Vec3::Zero(), &pre, &why));
  EXPECT_NE(why.find("starts later"), std::string::npos) << why;
  EXPECT_FALSE(stream.Integrate(2.0, 2.4, Vec3::Zero(), Vec3::Zero(), &pre, &why));
  EXPECT_NE(why.find("stops earlier"), std::string::npos) << why;
  // Within max_gap_s of the last sample the last reading is held.
  EXPECT_TRUE(stream.Integrate(2.1, 2.23, Vec3::Zero(), Vec3::Zero(), &pre, &why)) << why;
  EXPECT_EQ(stream.counts().gaps, 3);
}

TEST(ImuStream, KeepsAccelerometerOnlySamplesApart) {
  ImuStream stream{ImuOptions{}};
  ImuSample a;
  a.timestamp_s = 1.0;
  a.accel_m_s2 = Vec3(0.0, -9.8, 0.2);
  a.has_accel = true;
  EXPECT_TRUE(stream.Add(a));
  a.timestamp_s = 1.1;
  a.accel_m_s2 = Vec3(0.0, -9.6, 0.0);
  EXPECT_TRUE(stream.Add(a));
  EXPECT_TRUE(stream.empty());  // no gyro: nothing to preintegrate
  EXPECT_EQ(stream.counts().accel_only, 2);
  Vec3 mean;
  ASSERT_TRUE(stream.MeanAccel(0.0, 2.0, &mean));
  EXPECT_NEAR(mean.y(), -9.7, 1e-12);
  ImuPreintegration pre;
  EXPECT_FALSE(stream.Integrate(1.0, 1.1, Vec3::Zero(), Vec3::Zero(), &pre, nullptr));
}

}  // namespace
}  // namespace mmvo
