// A rosbag as a sequence: what the reader lists, pairs and reads; errors naming the bag and topics.
#include "mmvo_ros/bag_sequence.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>

#include <filesystem>

#include "common/test_support.h"
#include "mmvo/core/error.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo_ros/bag_writer.h"
#include "mmvo_ros/message_conversion.h"

namespace mmvo_ros {
namespace {

mmvo::SyntheticOptions SmallSequence(int frames) {
  mmvo::SyntheticOptions o;
  ApplyRosbagDefaults(&o);
  o.frames = frames;
  return o;
}

std_msgs::Header At(double t_s, uint32_t seq = 0) {
  std_msgs::Header h;
  h.stamp = StampFromSeconds(t_s);
  h.seq = seq;
  h.frame_id = "cam";
  return h;
}

// A bag with `n` 4x3 colour/depth pairs at 10 Hz from t = 100 s, written by hand.
struct HandBag {
  std::string path;
  rosbag::Bag bag;
  BagTopics topics;
  explicit HandBag(const std::string& name) : path(mmvo::test::MakeTempDir("ros_bag") + "/" + name) {
    bag.open(path, rosbag::bagmode::Write);
  }
  void Pair(double t, const std::string& color_encoding = "bgr8", int depth_w = 4, double depth_dt = 0.0) {
    sensor_msgs::Image c;
    c.header = At(t);
    c.encoding = color_encoding;
    c.width = 4;
    c.height = 3;
    c.step = 12;
    c.data.assign(36, 128);
    bag.write(topics.color, c.header.stamp, c);
    const cv::Mat depth(3, depth_w, CV_16UC1, cv::Scalar(1500));
    const sensor_msgs::Image d = DepthMessage(depth, At(t + depth_dt));
    bag.write(topics.depth, d.header.stamp, d);
  }
  void Close() { bag.close(); }
};

TEST(BagSequence, ReadsWhatTheWriterWrote) {
  const std::string path = mmvo::test::MakeTempDir("ros_bag") + "/synthetic.bag";
  mmvo::SyntheticSequence sequence(SmallSequence(6));
  WriteRosbag(sequence, path);
  const auto reader = OpenBagSequence(path, BagTopics{}, mmvo::DatasetOptions{});
  EXPECT_EQ(reader->Name(), "synthetic");
  ASSERT_EQ(reader->NumFrames(), 6);
  EXPECT_EQ(reader->FrameTimestamps(), sequence.FrameTimestamps());
  mmvo::CameraOptions camera;
  ASSERT_TRUE(reader->EmbeddedCamera(&camera));
  EXPECT_EQ(camera.fx, sequence.camera().options().fx);
  EXPECT_EQ(camera.cy, sequence.camera().options().cy);
  EXPECT_EQ(reader->Imu().size(), sequence.Imu().size());
  EXPECT_FALSE(reader->GroundTruth().empty());

  mmvo::RgbdFrame expected, frame;
  for (int i = 0; i < 6; ++i) {
    sequence.RenderFrame(i, &expected);
    const mmvo::ReadResult r = reader->Next(&frame);
    ASSERT_EQ(r.status, mmvo::ReadStatus::kOk) << r.error;
    EXPECT_EQ(frame.index, i);
    EXPECT_EQ(frame.timestamp_s, expected.timestamp_s);
    EXPECT_EQ(frame.depth_scale, 1000.0);
    EXPECT_EQ(cv::norm(frame.color, expected.color, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(frame.depth_raw, expected.depth_raw, cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(reader->Next(&frame).status, mmvo::ReadStatus::kEnd);
}

TEST(BagSequence, MissingTopicsAreListedWithWhatTheBagHas) {
  HandBag b("other_topics.bag");
  std_msgs::String s;
  s.data = "x";
  b.bag.write("/chatter", ros::Time(1, 0), s);
  b.Close();
  try {
    OpenBagSequence(b.path, BagTopics{}, mmvo::DatasetOptions{});
    FAIL() << "expected an IoError";
  } catch (const mmvo::IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(b.path), std::string::npos) << what;
    EXPECT_NE(what.find("no topic '/camera/color/image_raw' (colour)"), std::string::npos) << what;
    EXPECT_NE(what.find("/chatter [std_msgs/String, 1 messages]"), std::string::npos) << what;
  }
}

TEST(BagSequence, ATopicOfAnotherTypeIsNamed) {
  HandBag b("wrong_type.bag");
  std_msgs::String s;
  b.bag.write(b.topics.color, ros::Time(1, 0), s);
  b.Close();
  try {
    OpenBagSequence(b.path, BagTopics{}, mmvo::DatasetOptions{});
    FAIL() << "expected an IoError";
  } catch (const mmvo::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("is std_msgs/String, not sensor_msgs/Image"), std::string::npos) << e.what();
  }
}

TEST(BagSequence, RequestedOptionalTopicsMustExist) {
  HandBag b("no_imu.bag");
  b.Pair(100.0);
  b.Close();
  // Not asked for: no IMU, no camera info, fine.
  const auto reader = OpenBagSequence(b.path, BagTopics{}, mmvo::DatasetOptions{});
  EXPECT_EQ(reader->NumFrames(), 1);
  EXPECT_TRUE(reader->Imu().empty());
  mmvo::CameraOptions c;
  EXPECT_FALSE(reader->EmbeddedCamera(&c));
  // Asked for by name: an error.
  EXPECT_THROW(OpenBagSequence(b.path, ParseBagTopics("imu=/camera/imu"), mmvo::DatasetOptions{}), mmvo::IoError);
  EXPECT_THROW(OpenBagSequence(b.path, ParseBagTopics("info=/camera/info"), mmvo::DatasetOptions{}), mmvo::IoError);
}

TEST(BagSequence, NotABagIsAnErrorNamingTheFile) {
  const std::string dir = mmvo::test::MakeTempDir("ros_bag");
  mmvo::test::WriteFile(dir + "/text.bag", "this is not a bag\n");
  try {
    OpenBagSequence(dir + "/text.bag", BagTopics{}, mmvo::DatasetOptions{});
    FAIL() << "expected an IoError";
  } catch (const mmvo::IoError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/text.bag: not a readable rosbag"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OpenBagSequence(dir + "/missing.bag", BagTopics{}, mmvo::DatasetOptions{}), mmvo::IoError);
}

// The records of a bag file, walked as the format describes them (for damaging them on purpose).
struct RawRecord {
  size_t pos = 0, header_pos = 0, header_len = 0, data_pos = 0, data_len = 0;
  int op = -1;
};
uint32_t Le32At(const std::string& b, size_t p) {
  return static_cast<uint8_t>(b[p]) | static_cast<uint8_t>(b[p + 1]) << 8 | static_cast<uint8_t>(b[p + 2]) << 16 |
         static_cast<uint32_t>(static_cast<uint8_t>(b[p + 3])) << 24;
}
std::vector<RawRecord> WalkRecords(const std::string& bytes) {
  std::vector<RawRecord> out;
  for (size_t pos = 13; pos + 8 <= bytes.size();) {
    RawRecord r;
    r.pos = pos;
    r.header_len = Le32At(bytes, pos);
    r.header_pos = pos + 4;
    r.data_len = Le32At(bytes, r.header_pos + r.header_len);
    r.data_pos = r.header_pos + r.header_len + 4;
    const size_t op = bytes.find(std::string("op=", 3), r.header_pos);
    if (op != std::string::npos && op < r.header_pos + r.header_len) r.op = static_cast<uint8_t>(bytes[op + 3]);
    out.push_back(r);
    pos = r.data_pos + r.data_len;
  }
  return out;
}

// rosbag reads index offsets and chunk positions without bounds checks (a damaged index offset was
// a segmentation fault inside rosbag, found by the `rosbag` fuzz target): the reader checks them
// first and names the record.
TEST(BagSequence, DamagedIndexOffsetsAndChunkPositionsAreNamedErrors) {
  HandBag hand("indexed.bag");
  for (int i = 0; i < 3; ++i) hand.Pair(100.0 + 0.1 * i);
  hand.Close();
  const std::string good = mmvo::test::ReadFile(hand.path);
  const std::vector<RawRecord> records = WalkRecords(good);
  const auto find = [&](int op) {
    for (const RawRecord& r : records) {
      if (r.op == op) return r;
    }
    ADD_FAILURE() << "no record of op " << op;
    return RawRecord{};
  };
  const auto expect_error = [&](const std::string& bytes, const std::string& what) {
    const std::string path = hand.path + ".damaged.bag";
    mmvo::test::WriteFile(path, bytes);
    try {
      OpenBagSequence(path, hand.topics, mmvo::DatasetOptions{});
      ADD_FAILURE() << "expected an IoError with '" << what << "'";
    } catch (const mmvo::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": damaged rosbag: the record at byte "), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  EXPECT_NO_THROW(OpenBagSequence(hand.path, hand.topics, mmvo::DatasetOptions{}));

  // The first index entry's offset (after its 8-byte time) far past its chunk.
  const RawRecord index = find(0x04);
  ASSERT_GE(index.data_len, 12u);
  std::string far = good;
  far.replace(index.data_pos + 8, 4, std::string("\x00\xff\xff\xff", 4));
  expect_error(far, "(index data) entry 0 points to byte 4294967040 of a chunk of ");
  // An offset inside the chunk that is not where a record starts.
  std::string inside = good;
  inside.replace(index.data_pos + 8, 4, std::string("\x05\x00\x00\x00", 4));
  expect_error(inside, "(index data) entry 0: ");
  // A chunk-information record pointing at the bag header instead of a chunk.
  const RawRecord info = find(0x06);
  const size_t field = good.find("chunk_pos=", info.header_pos);
  ASSERT_LT(field, info.header_pos + info.header_len);
  std::string moved = good;
  moved.replace(field + 10, 8, std::string("\x0d\x00\x00\x00\x00\x00\x00\x00", 8));
  expect_error(moved, "(chunk information) points to byte 13, where no chunk record starts");
}

TEST(BagSequence, PairsByHeaderStampAndKeepsOrDropsUnpairedColour) {
  HandBag b("pairs.bag");
  b.Pair(100.2, "bgr8", 4, 0.005);
  b.Pair(100.0);                   // recorded out of order: the reader sorts by header stamp
  b.Pair(100.1, "bgr8", 4, 0.05);  // depth 50 ms away: no partner within 20 ms
  b.Close();
  const auto dropped = OpenBagSequence(b.path, BagTopics{}, mmvo::DatasetOptions{});
  ASSERT_EQ(dropped->NumFrames(), 2);
  EXPECT_EQ(dropped->FrameTimestamps(), (std::vector<double>{100.0, 100.2}));
  mmvo::DatasetOptions keep;
  keep.unpaired_color = "keep";
  const auto kept = OpenBagSequence(b.path, BagTopics{}, keep);
  ASSERT_EQ(kept->NumFrames(), 3);
  mmvo::RgbdFrame f;
  ASSERT_EQ(kept->Next(&f).status, mmvo::ReadStatus::kOk);
  ASSERT_EQ(kept->Next(&f).status, mmvo::ReadStatus::kOk);
  EXPECT_EQ(f.timestamp_s, 100.1);
  EXPECT_TRUE(f.depth_raw.empty());
  ASSERT_EQ(kept->Next(&f).status, mmvo::ReadStatus::kOk);
  EXPECT_DOUBLE_EQ(f.depth_timestamp_s, 100.205);
  EXPECT_NEAR(f.DepthAt(0, 0), 1.5, 1e-12);
}

TEST(BagSequence, BadMessagesMakeTheirFrameCorruptAndTheRestIsRead) {
  HandBag b("bad_messages.bag");
  b.Pair(100.0, "bayer_rggb8");
  b.Pair(100.1, "bgr8", 5);  // depth 5x3 against colour 4x3
  b.Pair(100.2);
  b.Close();
  const auto reader = OpenBagSequence(b.path, BagTopics{}, mmvo::DatasetOptions{});
  ASSERT_EQ(reader->NumFrames(), 3);
  mmvo::RgbdFrame f;
  mmvo::ReadResult r = reader->Next(&f);
  ASSERT_EQ(r.status, mmvo::ReadStatus::kCorrupt);
  EXPECT_NE(r.error.find("/camera/color/image_raw at 100.000000: colour image: unsupported encoding 'bayer_rggb8'"),
            std::string::npos)
      << r.error;
  r = reader->Next(&f);
  ASSERT_EQ(r.status, mmvo::ReadStatus::kCorrupt);
  EXPECT_NE(r.error.find("is 4x3 but depth /camera/aligned_depth_to_color/image_raw at 100.100000 is 5x3"),
            std::string::npos)
      << r.error;
  EXPECT_EQ(reader->Next(&f).status, mmvo::ReadStatus::kOk);
  EXPECT_EQ(reader->Next(&f).status, mmvo::ReadStatus::kEnd);
}

// roscpp resizes an image's data to the length the message states before checking the bytes are
// there: a damaged length makes that frame corrupt, named, instead of a huge allocation.
TEST(BagSequence, AnImageLengthPastItsMessageMakesItsFrameCorrupt) {
  HandBag b("image_length.bag");
  b.Pair(100.0);
  b.Pair(100.1);
  b.Close();
  std::string bytes = mmvo::test::ReadFile(b.path);
  // The first colour image: encoding "bgr8", is_bigendian, step 12, then the data length 36.
  const std::string pattern(
      "\x04\x00\x00\x00"
      "bgr8"
      "\x00"
      "\x0c\x00\x00\x00"
      "\x24\x00\x00\x00",
      17);
  const size_t at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at + 13, 4, std::string("\xff\xff\xff\x7f", 4));
  mmvo::test::WriteFile(b.path, bytes);
  const auto reader = OpenBagSequence(b.path, BagTopics{}, mmvo::DatasetOptions{});
  ASSERT_EQ(reader->NumFrames(), 2);
  mmvo::RgbdFrame f;
  const mmvo::ReadResult r = reader->Next(&f);
  ASSERT_EQ(r.status, mmvo::ReadStatus::kCorrupt);
  EXPECT_NE(r.error.find("/camera/color/image_raw at 100.000000: message could not be read (a length does not fit "
                         "the message's"),
            std::string::npos)
      << r.error;
  EXPECT_NE(r.error.find("data: 2147483647 elements of 1 bytes"), std::string::npos) << r.error;
  EXPECT_EQ(reader->Next(&f).status, mmvo::ReadStatus::kOk);
}

TEST(BagTopicsParse, OverridesDefaultsAndNamesBadItems) {
  const BagTopics t = ParseBagTopics("color=/c,depth=/d,imu=,gt=/g");
  EXPECT_EQ(t.color, "/c");
  EXPECT_EQ(t.depth, "/d");
  EXPECT_EQ(t.imu, "");
  EXPECT_FALSE(t.imu_required);
  EXPECT_EQ(t.ground_truth, "/g");
  EXPECT_TRUE(t.ground_truth_required);
  EXPECT_EQ(t.info, BagTopics{}.info);
  const auto message = [](const std::string& spec) {
    try {
      ParseBagTopics(spec);
    } catch (const mmvo::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("colour=/a,lidar=/b").find("unknown key 'lidar'"), std::string::npos);
  EXPECT_NE(message("depth").find("'depth' is not KEY=TOPIC"), std::string::npos);
  EXPECT_NE(message("depth=camera/depth").find("starts with '/'"), std::string::npos);
  EXPECT_NE(message("color=").find("cannot be empty"), std::string::npos);
  EXPECT_NE(message("gyro=/g").find("come together"), std::string::npos);
  EXPECT_TRUE(IsBagPath("a/b.bag"));
  EXPECT_FALSE(IsBagPath("a/bag"));
}

TEST(BagSequence, SeparateGyroAndAccelerometerStreamsAreMerged) {
  HandBag b("separate_imu.bag");
  b.Pair(100.0);
  for (int i = 0; i <= 10; ++i) {
    mmvo::ImuSample g;
    g.timestamp_s = 100.0 + 0.005 * i;
    g.has_gyro = true;
    g.gyro_rad_s = mmvo::Vec3(0.01 * i, 0, 0);
    b.bag.write("/camera/gyro/sample", StampFromSeconds(g.timestamp_s), ImuMessage(g, "imu"));
    if (i % 2 == 0) {
      mmvo::ImuSample a;
      a.timestamp_s = g.timestamp_s;
      a.has_accel = true;
      a.accel_m_s2 = mmvo::Vec3(0, 9.81, 0.1 * i);
      b.bag.write("/camera/accel/sample", StampFromSeconds(a.timestamp_s), ImuMessage(a, "imu"));
    }
  }
  b.Close();
  const auto reader = OpenBagSequence(b.path, ParseBagTopics("gyro=/camera/gyro/sample,accel=/camera/accel/sample"),
                                      mmvo::DatasetOptions{});
  ASSERT_EQ(reader->Imu().size(), 11u);
  const mmvo::ImuSample& mid = reader->Imu()[1];  // between accelerometer samples 0 and 2
  EXPECT_TRUE(mid.has_gyro && mid.has_accel);
  EXPECT_NEAR(mid.accel_m_s2.z(), 0.1, 1e-12);
  EXPECT_NEAR(mid.gyro_rad_s.x(), 0.01, 1e-12);
}

}  // namespace
}  // namespace mmvo_ros
