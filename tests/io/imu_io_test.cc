#include "mmvo/io/imu_io.h"

#include <gtest/gtest.h>

#include "io/sequence_fixture.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

using test::MessageOf;

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = test::MakeTempDir("imu") + "/" + name;
  test::WriteFile(path, text);
  return path;
}

TEST(ImuIo, ReadsGyroAndAccel) {
  const std::string path = Write("imu.txt",
                                 "# timestamp_s gx gy gz ax ay az\n"
                                 "1.000 0.1 -0.2 0.3 0.5 9.81 -0.4\n\n1.004,0.2,0.0,0.1,0.6,9.79,-0.3\n");
  const ImuSamples s = ReadImuFile(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].timestamp_s, 1.0);
  EXPECT_TRUE(s[0].gyro_rad_s.isApprox(Vec3(0.1, -0.2, 0.3), 1e-15));
  EXPECT_TRUE(s[0].accel_m_s2.isApprox(Vec3(0.5, 9.81, -0.4), 1e-15));
  EXPECT_TRUE(s[1].has_gyro && s[1].has_accel);
  EXPECT_DOUBLE_EQ(s[1].accel_m_s2.y(), 9.79);
}

TEST(ImuIo, ReadsAccelerometerOnly) {
  const std::string path = Write("accelerometer.txt",
                                 "# accelerometer data\n# timestamp ax ay az\n"
                                 "1305031101.176190 0.107765 7.914769 -6.274340\n"
                                 "1305031101.177330 0.2 7.9 -6.3\n");
  const ImuSamples s = ReadAccelerometerFile(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].timestamp_s, 1305031101.176190, 1e-6);
  EXPECT_NEAR(s[0].accel_m_s2.z(), -6.274340, 1e-12);
  EXPECT_TRUE(s[0].has_accel);
  EXPECT_FALSE(s[0].has_gyro);
  EXPECT_EQ(s[0].gyro_rad_s, Vec3::Zero());
}

TEST(ImuIo, ErrorsNameFileAndLine) {
  std::string e = MessageOf<IoError>([] { ReadImuFile("/nonexistent/imu.txt"); });
  EXPECT_EQ(e, "/nonexistent/imu.txt: cannot open file (missing or unreadable)");
  const std::string short_line = Write("imu.txt", "# h\n1.0 0 0 0 0 0 9.8\n1.1 0 0 0 0 9.8\n");
  e = MessageOf<IoError>([&] { ReadImuFile(short_line); });
  EXPECT_EQ(e, short_line + ":3: expected 7 fields, found 6");
  const std::string not_number = Write("acc.txt", "1.0 0 9.8 0\n1.1 0 nan? 0\n");
  e = MessageOf<IoError>([&] { ReadAccelerometerFile(not_number); });
  EXPECT_EQ(e, not_number + ":2: field 3 'nan?' is not a number");
  const std::string repeated = Write("acc.txt", "# a\n# b\n1.0 0 9.8 0\n1.0 0 9.8 0\n");
  e = MessageOf<IoError>([&] { ReadAccelerometerFile(repeated); });
  EXPECT_EQ(e, repeated + ":4: timestamp 1.0 does not increase");
}

TEST(ImuIo, ColumnsUnitsAndNanosecondStamps) {
  // A recording with nanosecond stamps last, deg/s and g, a header line and an ignored column.
  const std::string path = Write("imu.csv",
                                 "ax,ay,az,gx,gy,gz,temperature,stamp_ns\n"
                                 "0,-1,0,90,0,-180,31.5,1700000000123456789\n"
                                 "0,-1,0.5,0,45,0,31.5,1700000000128456789\n");
  ImuFileFormat f;
  f.columns = {"ax", "ay", "az", "gx", "gy", "gz", "skip", "t"};
  f.timestamp_unit = "ns";
  f.gyro_unit = "deg_s";
  f.accel_unit = "g";
  f.header_lines = 1;
  const ImuSamples s = ReadImuFile(path, f);
  ASSERT_EQ(s.size(), 2u);
  // Exact to the double's resolution at 1.7e9 s (0.24 us), not the 256 ns of parsing 1.7e18.
  EXPECT_NEAR(s[0].timestamp_s, 1700000000.123456789, 3e-7);
  EXPECT_NEAR(s[1].timestamp_s - s[0].timestamp_s, 0.005, 1e-6);
  const double pi = 3.14159265358979323846;
  EXPECT_TRUE(s[0].gyro_rad_s.isApprox(Vec3(pi / 2, 0, -pi), 1e-12));
  EXPECT_TRUE(s[0].accel_m_s2.isApprox(Vec3(0, -9.80665, 0), 1e-12));
  EXPECT_NEAR(s[1].accel_m_s2.z(), 0.5 * 9.80665, 1e-12);
  // A line with a different number of fields names the file and line.
  const std::string extra = Write("imu.txt", "1.0 0 0 0 0 9.8 0 7\n");
  EXPECT_EQ(MessageOf<IoError>([&] { ReadImuFile(extra); }), extra + ":1: expected 7 fields, found 8");
}

TEST(ImuIo, BadFormatOptionsNameTheKey) {
  ImuFileFormat f;
  f.columns = {"t", "gx", "gy", "gz", "ax", "ay"};
  EXPECT_NE(MessageOf<ConfigError>([&] { f.Validate(); }).find("dataset.imu.columns: column 'az'"), std::string::npos);
  f = ImuFileFormat{};
  f.gyro_columns = {"t", "gx", "gy", "gz", "ax"};
  EXPECT_NE(MessageOf<ConfigError>([&] { f.Validate(); }).find("dataset.imu.gyro_columns: column 'ax' does not belong"),
            std::string::npos);
  f = ImuFileFormat{};
  f.columns[2] = "wz";
  EXPECT_NE(MessageOf<ConfigError>([&] { f.Validate(); }).find("unknown column 'wz'"), std::string::npos);
  f = ImuFileFormat{};
  f.gyro_file = "gyro.txt";
  EXPECT_NE(MessageOf<ConfigError>([&] { f.Validate(); }).find("need both gyro_file and accel_file"),
            std::string::npos);
}

TEST(ImuIo, SeparateStreamsAreMergedAtTheGyroStamps) {
  // Gyro at 250 Hz, accelerometer at 400 Hz (a D435i), accelerometer ramping linearly in x; the
  // first gyro sample precedes the accelerometer and one falls into a 0.2 s accelerometer gap.
  std::string gyro = "# t gx gy gz\n", accel = "# t ax ay az\n";
  for (int k = 0; k <= 100; ++k) {
    gyro += std::to_string(10.0 + 0.004 * k - 0.001) + " 0.1 0.2 0.3\n";
  }
  for (int k = 0; k <= 160; ++k) {
    if (k > 80 && k < 160) continue;  // no samples strictly between 10.2 and 10.4 s
    const double t = 10.0 + 0.0025 * k;
    accel += std::to_string(t) + " " + std::to_string(2.0 * (t - 10.0)) + " -9.8 0\n";
  }
  const std::string dir = test::MakeTempDir("imu-separate");
  test::WriteFile(dir + "/gyro.txt", gyro);
  test::WriteFile(dir + "/accel.txt", accel);
  ImuFileFormat f;
  f.gyro_file = "gyro.txt";
  f.accel_file = "accel.txt";
  int dropped = -1;
  const ImuSamples s = ReadSeparateImuFiles(dir + "/gyro.txt", dir + "/accel.txt", f, 0.1, &dropped);
  // Left out: the first gyro sample (before the accelerometer) and the ones inside the gap.
  int in_gap = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t = 10.0 + 0.004 * k - 0.001;
    if (t > 10.2 && t < 10.4) ++in_gap;
  }
  EXPECT_EQ(dropped, 1 + in_gap);
  ASSERT_EQ(static_cast<int>(s.size()), 101 - dropped);
  for (const ImuSample& x : s) {
    ASSERT_TRUE(x.has_gyro && x.has_accel);
    EXPECT_NEAR(x.accel_m_s2.x(), 2.0 * (x.timestamp_s - 10.0), 1e-9) << x.timestamp_s;
    EXPECT_NEAR(x.accel_m_s2.y(), -9.8, 1e-12);
  }
  // The same through a sequence folder's dataset options.
  EXPECT_EQ(LoadSequenceImu(dir, "", f, "seq").size(), s.size());
  f.accel_file = "missing.txt";
  EXPECT_EQ(MessageOf<IoError>([&] { LoadSequenceImu(dir, "", f, "seq"); }),
            dir + "/missing.txt: cannot open file (missing or unreadable)");
}

}  // namespace
}  // namespace mmvo
