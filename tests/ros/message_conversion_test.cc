// ROS message <-> MMVO conversions: encodings, buffer checks, depth units, camera_info, stamps, IMU.
#include "mmvo_ros/message_conversion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace mmvo_ros {
namespace {

sensor_msgs::Image MakeImage(const std::string& encoding, uint32_t w, uint32_t h, uint32_t bytes_per_pixel) {
  sensor_msgs::Image m;
  m.encoding = encoding;
  m.width = w;
  m.height = h;
  m.step = w * bytes_per_pixel;
  m.data.assign(static_cast<size_t>(m.step) * h, 0);
  return m;
}

TEST(ColorFromMessage, ConvertsEveryEncodingToBgr) {
  sensor_msgs::Image rgb = MakeImage("rgb8", 2, 1, 3);
  rgb.data = {10, 20, 30, 40, 50, 60};
  cv::Mat bgr;
  ASSERT_EQ(ColorFromMessage(rgb, &bgr), "");
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(60, 50, 40));

  sensor_msgs::Image b = rgb;
  b.encoding = "bgr8";
  ASSERT_EQ(ColorFromMessage(b, &bgr), "");
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));

  sensor_msgs::Image mono = MakeImage("mono8", 2, 2, 1);
  mono.data = {1, 2, 3, 4};
  ASSERT_EQ(ColorFromMessage(mono, &bgr), "");
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 1), cv::Vec3b(4, 4, 4));

  sensor_msgs::Image rgba = MakeImage("rgba8", 1, 1, 4);
  rgba.data = {1, 2, 3, 255};
  ASSERT_EQ(ColorFromMessage(rgba, &bgr), "");
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(3, 2, 1));
}

TEST(ColorFromMessage, HonoursRowPadding) {
  sensor_msgs::Image m = MakeImage("mono8", 2, 2, 1);
  m.step = 4;  // two bytes of padding per row
  m.data = {7, 8, 99, 99, 9, 10, 99, 99};
  cv::Mat bgr;
  ASSERT_EQ(ColorFromMessage(m, &bgr), "");
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 0), cv::Vec3b(9, 9, 9));
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 1), cv::Vec3b(10, 10, 10));
}

TEST(ColorFromMessage, NamesWhatIsWrong) {
  cv::Mat bgr;
  EXPECT_NE(ColorFromMessage(MakeImage("bayer_rggb8", 4, 4, 1), &bgr).find("unsupported encoding 'bayer_rggb8'"),
            std::string::npos);
  sensor_msgs::Image short_data = MakeImage("bgr8", 4, 4, 3);
  short_data.data.resize(10);
  EXPECT_NE(ColorFromMessage(short_data, &bgr).find("data holds 10 bytes"), std::string::npos);
  sensor_msgs::Image short_step = MakeImage("bgr8", 4, 4, 3);
  short_step.step = 5;
  EXPECT_NE(ColorFromMessage(short_step, &bgr).find("step 5 is shorter than a row"), std::string::npos);
  EXPECT_NE(ColorFromMessage(MakeImage("bgr8", 0, 4, 3), &bgr).find("empty image"), std::string::npos);
}

TEST(DepthFromMessage, MillimetresKeepTheirUnitsAndBigEndianIsSwapped) {
  sensor_msgs::Image m = MakeImage("16UC1", 2, 1, 2);
  const uint16_t v[2] = {1234, 0};
  std::memcpy(m.data.data(), v, 4);
  cv::Mat raw;
  double scale = 0.0;
  ASSERT_EQ(DepthFromMessage(m, &raw, &scale), "");
  EXPECT_EQ(scale, 1000.0);
  EXPECT_EQ(raw.at<uint16_t>(0, 0), 1234);
  EXPECT_EQ(raw.at<uint16_t>(0, 1), 0);

  m.is_bigendian = 1;
  m.data = {0x04, 0xD2, 0x00, 0x01};  // 1234, 1 big-endian
  ASSERT_EQ(DepthFromMessage(m, &raw, &scale), "");
  EXPECT_EQ(raw.at<uint16_t>(0, 0), 1234);
  EXPECT_EQ(raw.at<uint16_t>(0, 1), 1);
}

TEST(DepthFromMessage, MetresBecomeRawUnitsAndInvalidDepthIsNoMeasurement) {
  const float values[6] = {
      1.5f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), -2.0f, 20.0f, 0.0f};
  sensor_msgs::Image m = MakeImage("32FC1", 6, 1, 4);
  std::memcpy(m.data.data(), values, sizeof(values));
  cv::Mat raw;
  double scale = 0.0;
  int invalid = -1;
  ASSERT_EQ(DepthFromMessage(m, &raw, &scale, &invalid), "");
  EXPECT_EQ(scale, kFloatDepthUnitsPerMetre);
  EXPECT_EQ(raw.at<uint16_t>(0, 0), 7500);  // 1.5 m
  for (int u = 1; u < 6; ++u) EXPECT_EQ(raw.at<uint16_t>(0, u), 0) << u;
  EXPECT_EQ(invalid, 3);  // inf, negative and 20 m; NaN and 0 are "no measurement" by convention
}

TEST(DepthFromMessage, NamesWhatIsWrong) {
  cv::Mat raw;
  double scale;
  EXPECT_NE(DepthFromMessage(MakeImage("8UC1", 2, 2, 1), &raw, &scale).find("unsupported encoding '8UC1'"),
            std::string::npos);
  sensor_msgs::Image odd = MakeImage("16UC1", 2, 2, 2);
  odd.step = 5;
  odd.data.resize(10);
  EXPECT_NE(DepthFromMessage(odd, &raw, &scale).find("not a whole number"), std::string::npos);
  sensor_msgs::Image truncated = MakeImage("32FC1", 4, 4, 4);
  truncated.data.resize(3);
  EXPECT_NE(DepthFromMessage(truncated, &raw, &scale).find("data holds 3 bytes"), std::string::npos);
}

TEST(CameraFromInfo, ReadsPinholeAndPlumbBob) {
  mmvo::CameraOptions c;
  c.fx = 600.5;
  c.fy = 601.25;
  c.cx = 320.125;
  c.cy = 240.75;
  c.k1 = 0.1;
  c.p2 = -0.001;
  std_msgs::Header h;
  h.frame_id = "cam";
  mmvo::CameraOptions back;
  ASSERT_EQ(CameraFromInfo(InfoFromCamera(c, h), &back), "");
  EXPECT_EQ(back.fx, c.fx);
  EXPECT_EQ(back.fy, c.fy);
  EXPECT_EQ(back.cx, c.cx);
  EXPECT_EQ(back.cy, c.cy);
  EXPECT_EQ(back.k1, c.k1);
  EXPECT_EQ(back.p2, c.p2);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.name, "cam");
  EXPECT_EQ(back.depth_scale, 1000.0);
}

TEST(CameraFromInfo, RefusesWhatTheModelCannotRepresent) {
  std_msgs::Header h;
  sensor_msgs::CameraInfo info = InfoFromCamera(mmvo::CameraOptions{}, h);
  mmvo::CameraOptions c;
  sensor_msgs::CameraInfo rational = info;
  rational.distortion_model = "rational_polynomial";
  rational.D = {0, 0, 0, 0, 0, 0.2, 0, 0};
  EXPECT_NE(CameraFromInfo(rational, &c).find("coefficient 5"), std::string::npos);
  rational.D = {0.1, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(CameraFromInfo(rational, &c), "");
  sensor_msgs::CameraInfo fisheye = info;
  fisheye.distortion_model = "equidistant";
  fisheye.D = {0.1, 0, 0, 0};
  EXPECT_NE(CameraFromInfo(fisheye, &c).find("'equidistant'"), std::string::npos);
  fisheye.D = {0, 0, 0, 0, 0};  // RealSense colour: another model name, no distortion
  EXPECT_EQ(CameraFromInfo(fisheye, &c), "");
  sensor_msgs::CameraInfo zero = info;
  zero.K = {};
  EXPECT_NE(CameraFromInfo(zero, &c).find("pinhole matrix"), std::string::npos);
  sensor_msgs::CameraInfo nan = info;
  nan.K[2] = std::nan("");
  EXPECT_NE(CameraFromInfo(nan, &c).find("non-finite"), std::string::npos);
  sensor_msgs::CameraInfo unsized = info;
  unsized.width = 0;
  EXPECT_NE(CameraFromInfo(unsized, &c).find("width and height"), std::string::npos);
}

TEST(StampSeconds, AgreesWithTheTextReadersToTheBit) {
  // The same instant as a decimal in a text file and as a ROS stamp gives the same double.
  const char* texts[] = {"1000.033333", "1305031102.175304", "1.000000001", "1700000000.123456789", "0.5"};
  for (const char* text : texts) {
    const double t = std::strtod(text, nullptr);
    const ros::Time stamp = StampFromSeconds(t);
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%u.%09u", stamp.sec, stamp.nsec);
    EXPECT_EQ(StampSeconds(stamp), std::strtod(buf, nullptr)) << text;
  }
  // Stamps every 1/30 s rounded to the microsecond, as the synthetic sequences write them.
  for (int i = 0; i < 3000; ++i) {
    char text[40];
    std::snprintf(text, sizeof(text), "%.6f", 1000.0 + i / 30.0);
    const double t = std::strtod(text, nullptr);
    ASSERT_EQ(StampSeconds(StampFromSeconds(t)), t) << text;
  }
}

TEST(ImuFromMessage, CovarianceMinusOneMeansNotProvided) {
  mmvo::ImuSample s;
  s.timestamp_s = 12.25;
  s.gyro_rad_s = mmvo::Vec3(0.1, -0.2, 0.3);
  s.has_gyro = true;
  s.has_accel = false;
  const sensor_msgs::Imu m = ImuMessage(s, "imu");
  EXPECT_EQ(m.linear_acceleration_covariance[0], -1.0);
  const mmvo::ImuSample back = ImuFromMessage(m);
  EXPECT_TRUE(back.has_gyro);
  EXPECT_FALSE(back.has_accel);
  EXPECT_EQ(back.timestamp_s, 12.25);
  EXPECT_EQ(back.gyro_rad_s, s.gyro_rad_s);
}

TEST(LinkMessage, NamesBothOriginsAndCarriesThePoseAndCovariance) {
  mmvo::OriginLink l;
  l.from_origin = 2;
  l.to_origin = 0;
  l.frame_index = 640;
  l.T_to_from = mmvo::Isometry3(Eigen::AngleAxisd(0.3, mmvo::Vec3::UnitZ()));
  l.T_to_from.translation() = mmvo::Vec3(1.0, -2.0, 0.5);
  l.covariance.diagonal() << 1e-4, 4e-4, 9e-4, 1e-6, 1e-6, 4e-6;
  const nav_msgs::Odometry m = LinkMessage(l, ros::Time(12, 5), "mmvo_origin");
  EXPECT_EQ(m.header.frame_id, "mmvo_origin_0");
  EXPECT_EQ(m.child_frame_id, "mmvo_origin_2");
  EXPECT_EQ(m.header.seq, 640u);
  EXPECT_DOUBLE_EQ(m.pose.pose.position.x, 1.0);
  EXPECT_DOUBLE_EQ(m.pose.pose.position.y, -2.0);
  EXPECT_NEAR(m.pose.pose.orientation.z, std::sin(0.15), 1e-12);
  // Rotated into A's axes: the trace (total variance) is kept, z is unchanged by a rotation about z.
  EXPECT_NEAR(m.pose.covariance[0] + m.pose.covariance[7] + m.pose.covariance[14], 14e-4, 1e-12);
  EXPECT_NEAR(m.pose.covariance[14], 9e-4, 1e-12);
  EXPECT_NEAR(m.pose.covariance[35], 4e-6, 1e-15);
  EXPECT_EQ(m.twist.covariance[0], -1.0);
}

}  // namespace
}  // namespace mmvo_ros
