#include "mmvo_ros/bag_sequence.h"

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <spdlog/spdlog.h>
#include <std_msgs/Header.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "bag_records.h"
#include "message_bounds.h"
#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"
#include "mmvo/core/logging.h"
#include "mmvo_ros/message_conversion.h"

namespace mmvo_ros {
namespace detail {

// The leading std_msgs/Header of any message that starts with one (Image, CameraInfo, Imu,
// PoseStamped): deserialised alone, so that listing a bag's image stamps does not copy the images.
struct LeadingHeader {
  std_msgs::Header header;
};

}  // namespace detail
}  // namespace mmvo_ros

namespace ros {
namespace message_traits {
// "*" accepts a message of any type; the reader checks the connection's type before using it.
template <>
struct MD5Sum<mmvo_ros::detail::LeadingHeader> {
  static const char* value() { return "*"; }
  static const char* value(const mmvo_ros::detail::LeadingHeader&) { return "*"; }
};
template <>
struct DataType<mmvo_ros::detail::LeadingHeader> {
  static const char* value() { return "*"; }
  static const char* value(const mmvo_ros::detail::LeadingHeader&) { return "*"; }
};
template <>
struct Definition<mmvo_ros::detail::LeadingHeader> {
  static const char* value() { return ""; }
  static const char* value(const mmvo_ros::detail::LeadingHeader&) { return ""; }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<mmvo_ros::detail::LeadingHeader> {
  template <typename Stream>
  inline static void read(Stream& stream, mmvo_ros::detail::LeadingHeader& m) {
    stream.next(m.header);
  }
};
}  // namespace serialization
}  // namespace ros

namespace mmvo_ros {

namespace {

namespace fs = std::filesystem;
using mmvo::IoError;

std::string StampText(double t_s) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.6f", t_s);
  return buf;
}

struct TopicInfo {
  std::string type;
  size_t messages = 0;
};

// m.instantiate<Msg>(), with the variable-length arrays' lengths checked against the message's
// bytes first (message_bounds.h): roscpp would allocate what a damaged length says. Null when the
// message is of another type; std::runtime_error when a length does not fit.
template <typename Msg>
boost::shared_ptr<Msg> ReadChecked(const rosbag::MessageInstance& m) {
  if (!m.isType<Msg>()) return {};
  std::vector<uint8_t> raw(m.size());
  ros::serialization::OStream out(raw.data(), static_cast<uint32_t>(raw.size()));
  m.write(out);
  const std::string bad =
      detail::CheckArrayLengths(ros::message_traits::DataType<Msg>::value(), raw.data(), raw.size());
  if (!bad.empty())
    throw std::runtime_error("a length does not fit the message's " + std::to_string(raw.size()) + " bytes: " + bad);
  auto msg = boost::make_shared<Msg>();
  ros::serialization::IStream in(raw.data(), static_cast<uint32_t>(raw.size()));
  ros::serialization::deserialize(in, *msg);
  return msg;
}

// A bag cut short (a recorder killed, a copy interrupted) lacks its index; rosbag can rebuild it.
constexpr const char* kReindexHint =
    "; if the recording was cut short, `rosbag reindex` on a copy of it may rebuild its index";

class BagSequenceReader : public mmvo::SequenceReader {
 public:
  BagSequenceReader(const std::string& path, const BagTopics& topics, const mmvo::DatasetOptions& dataset)
      : path_(path), topics_(topics), log_(mmvo::Logger("io")) {
    dataset.Validate();
    name_ = fs::path(path).stem().string();
    std::error_code ec;
    const std::string kind = mmvo::NotARegularFile(path);
    if (!kind.empty()) throw IoError(path + ": " + kind + ", not a rosbag file");
    if (!fs::is_regular_file(path, ec)) throw IoError(path + ": no such rosbag file");
    detail::CheckBagRecords(path);
    try {
      bag_.open(path, rosbag::bagmode::Read);
    } catch (const std::exception& e) {  // rosbag::BagException and the like
      throw IoError(path + ": not a readable rosbag (" + e.what() + ")" + kReindexHint);
    }
    try {
      Index(dataset);
    } catch (const mmvo::Error&) {
      throw;
    } catch (const rosbag::BagException& e) {
      throw IoError(path + ": damaged rosbag (" + e.what() + ")" + kReindexHint);
    } catch (const ros::Exception& e) {
      throw IoError(path + ": a message could not be read (" + e.what() + ")");
    } catch (const std::exception& e) {  // e.g. a length field that asks for more memory than there is
      throw IoError(path + ": damaged rosbag (" + e.what() + ")");
    }
  }

  std::string Name() const override { return name_; }
  std::vector<std::string> InputFiles() const override { return {path_}; }
  int NumFrames() const override { return static_cast<int>(frames_.size()); }
  const mmvo::Trajectory& GroundTruth() const override { return ground_truth_; }
  const mmvo::ImuSamples& Imu() const override { return imu_; }
  bool EmbeddedCamera(mmvo::CameraOptions* camera) const override {
    if (!has_camera_) return false;
    *camera = camera_;
    return true;
  }
  std::vector<double> FrameTimestamps() const override {
    std::vector<double> out;
    out.reserve(frames_.size());
    for (const Pair& p : frames_) out.push_back(p.color_s);
    return out;
  }

  mmvo::ReadResult Next(mmvo::RgbdFrame* frame) override {
    if (cursor_ >= frames_.size()) return {mmvo::ReadStatus::kEnd, ""};
    const int index = static_cast<int>(cursor_);
    const Pair& p = frames_[cursor_++];
    *frame = mmvo::RgbdFrame();
    frame->index = index;
    frame->timestamp_s = p.color_s;
    frame->depth_timestamp_s = p.depth_s;
    frame->color_path = path_ + ":" + topics_.color + "@" + StampText(p.color_s);
    std::string error = ReadColor(p, &frame->color);
    if (error.empty() && p.depth >= 0) error = ReadDepth(p, &frame->depth_raw, &frame->depth_scale);
    if (error.empty() && !frame->depth_raw.empty() && frame->depth_raw.size() != frame->color.size()) {
      error = path_ + ": colour " + topics_.color + " at " + StampText(p.color_s) + " is " +
              std::to_string(frame->color.cols) + "x" + std::to_string(frame->color.rows) + " but depth " +
              topics_.depth + " at " + StampText(p.depth_s) + " is " + std::to_string(frame->depth_raw.cols) + "x" +
              std::to_string(frame->depth_raw.rows);
    }
    if (!error.empty()) {
      frame->color = cv::Mat();
      frame->depth_raw = cv::Mat();
      return {mmvo::ReadStatus::kCorrupt, error};
    }
    return {mmvo::ReadStatus::kOk, ""};
  }

 private:
  struct Pair {
    int color = -1;
    int depth = -1;  // -1: no depth partner (dataset.unpaired_color: keep)
    double color_s = 0.0;
    double depth_s = 0.0;
  };
  struct Stamped {
    double t_s;
    size_t message;
  };

  std::string Where(const std::string& topic, double t_s) const {
    return path_ + ": " + topic + " at " + StampText(t_s) + ": ";
  }

  template <typename Msg>
  boost::shared_ptr<Msg> Instantiate(const rosbag::MessageInstance& m, const std::string& topic, double t_s,
                                     std::string* error) {
    try {
      boost::shared_ptr<Msg> msg = ReadChecked<Msg>(m);
      if (!msg) *error = Where(topic, t_s) + "not a " + ros::message_traits::DataType<Msg>::value();
      return msg;
    } catch (const std::exception& e) {  // rosbag::BagException, ros::serialization errors
      *error = Where(topic, t_s) + "message could not be read (" + e.what() + ")";
      return {};
    }
  }

  std::string ReadColor(const Pair& p, cv::Mat* bgr) {
    std::string error;
    const auto msg =
        Instantiate<sensor_msgs::Image>(color_msgs_[static_cast<size_t>(p.color)], topics_.color, p.color_s, &error);
    if (!msg) return error;
    error = ColorFromMessage(*msg, bgr);
    return error.empty() ? "" : Where(topics_.color, p.color_s) + error;
  }

  std::string ReadDepth(const Pair& p, cv::Mat* raw, double* scale) {
    std::string error;
    const auto msg =
        Instantiate<sensor_msgs::Image>(depth_msgs_[static_cast<size_t>(p.depth)], topics_.depth, p.depth_s, &error);
    if (!msg) return error;
    int invalid = 0;
    error = DepthFromMessage(*msg, raw, scale, &invalid);
    if (!error.empty()) return Where(topics_.depth, p.depth_s) + error;
    if (invalid > 0) {
      if (!warned_invalid_depth_) {
        warned_invalid_depth_ = true;
        log_->warn(
            "{}{} depth pixel(s) negative, infinite or beyond {:.1f} m read as 'no measurement' (reported for "
            "the first such frame only)",
            Where(topics_.depth, p.depth_s), invalid, 65535.0 / kFloatDepthUnitsPerMetre);
      }
    }
    return "";
  }

  std::map<std::string, TopicInfo> Topics() {
    std::map<std::string, TopicInfo> out;
    rosbag::View all(bag_);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) out[c->topic].type = c->datatype;
    for (auto& kv : out) kv.second.messages = rosbag::View(bag_, rosbag::TopicQuery(kv.first)).size();
    return out;
  }

  // Throws when a required topic is missing or of another type; false for a missing optional one.
  bool Check(const std::map<std::string, TopicInfo>& topics, const std::string& role, const std::string& name,
             const std::string& type, bool required) {
    if (name.empty()) return false;
    const auto it = topics.find(name);
    if (it != topics.end() && it->second.type == type && it->second.messages > 0) return true;
    if (!required) {
      if (it != topics.end()) {
        log_->warn("{}: topic {} ({}) is {}, not {}: not used", path_, name, role, it->second.type, type);
      }
      return false;
    }
    std::ostringstream os;
    os << path_ << ": ";
    if (it == topics.end()) {
      os << "no topic '" << name << "' (" << role << ")";
    } else if (it->second.type != type) {
      os << "topic '" << name << "' (" << role << ") is " << it->second.type << ", not " << type;
    } else {
      os << "topic '" << name << "' (" << role << ") has no messages";
    }
    os << "; the bag has ";
    if (topics.empty()) os << "no topics";
    bool first = true;
    for (const auto& kv : topics) {
      os << (first ? "" : ", ") << kv.first << " [" << kv.second.type << ", " << kv.second.messages << " messages]";
      first = false;
    }
    os << " (choose them with --topics color=...,depth=...,info=...,imu=...)";
    throw IoError(os.str());
  }

  // Header stamps of the messages of `topic` in the bag's time order, each after the one before:
  // a message whose header stamp is not after the latest so far (a stamp going backwards, or a
  // repeated one) is skipped with a warning, as the node skips it live (front_end_node.h).
  std::vector<Stamped> ListStamps(const std::string& topic, std::vector<rosbag::MessageInstance>* messages) {
    std::vector<Stamped> stamps;
    rosbag::View view(bag_, rosbag::TopicQuery(topic));
    size_t repeated = 0, backwards = 0;
    double first_backwards = 0.0;
    for (const rosbag::MessageInstance& m : view) {
      const auto h = m.instantiate<detail::LeadingHeader>();
      if (!h) continue;
      const double t = StampSeconds(h->header.stamp);
      if (!stamps.empty() && !(t > stamps.back().t_s)) {
        if (t == stamps.back().t_s) {
          ++repeated;
        } else if (backwards++ == 0) {
          first_backwards = t;
        }
        continue;
      }
      stamps.push_back({t, messages->size()});
      messages->push_back(m);
    }
    if (repeated > 0) {
      log_->warn("{}: {} message(s) on {} repeat an earlier header stamp: the first of each is used", path_, repeated,
                 topic);
    }
    if (backwards > 0) {
      log_->warn(
          "{}: {} message(s) on {} have a header stamp before an earlier message's (the first at {:.6f}): "
          "skipped, as the node skips a stamp going backwards",
          path_, backwards, topic, first_backwards);
    }
    return stamps;
  }

  template <typename Fn>
  void ForEach(const std::string& topic, Fn&& fn) {
    rosbag::View view(bag_, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) fn(m);
  }

  mmvo::ImuSamples ReadImuTopic(const std::string& topic) {
    mmvo::ImuSamples out;
    ForEach(topic, [&](const rosbag::MessageInstance& m) {
      if (const auto msg = m.instantiate<sensor_msgs::Imu>()) out.push_back(ImuFromMessage(*msg));
    });
    std::stable_sort(out.begin(), out.end(),
                     [](const mmvo::ImuSample& a, const mmvo::ImuSample& b) { return a.timestamp_s < b.timestamp_s; });
    return out;
  }

  void Index(const mmvo::DatasetOptions& dataset) {
    const std::map<std::string, TopicInfo> topics = Topics();
    Check(topics, "colour", topics_.color, "sensor_msgs/Image", true);
    Check(topics, "depth", topics_.depth, "sensor_msgs/Image", true);
    const bool info = Check(topics, "camera info", topics_.info, "sensor_msgs/CameraInfo", topics_.info_required);
    const bool separate = !topics_.gyro.empty() || !topics_.accel.empty();
    const bool imu = !separate && Check(topics, "IMU", topics_.imu, "sensor_msgs/Imu", topics_.imu_required);
    if (separate) {
      Check(topics, "gyro", topics_.gyro, "sensor_msgs/Imu", true);
      Check(topics, "accelerometer", topics_.accel, "sensor_msgs/Imu", true);
    }
    const bool gt =
        Check(topics, "ground truth", topics_.ground_truth, "geometry_msgs/PoseStamped", topics_.ground_truth_required);

    const std::vector<Stamped> color = ListStamps(topics_.color, &color_msgs_);
    const std::vector<Stamped> depth = ListStamps(topics_.depth, &depth_msgs_);
    std::vector<double> tc, td;
    for (const Stamped& s : color) tc.push_back(s.t_s);
    for (const Stamped& s : depth) td.push_back(s.t_s);
    const auto pairs = mmvo::AssociateTimestamps(tc, td, dataset.max_association_diff_s);
    if (pairs.empty()) {
      throw IoError(path_ + ": no colour message on " + topics_.color + " has a depth message on " + topics_.depth +
                    " within " + std::to_string(dataset.max_association_diff_s) +
                    " s (dataset.max_association_diff_s) of its header stamp");
    }
    const bool keep = dataset.unpaired_color == "keep";
    size_t next_pair = 0;
    int unpaired = 0;
    for (size_t i = 0; i < color.size(); ++i) {
      Pair p;
      p.color = static_cast<int>(color[i].message);
      p.color_s = color[i].t_s;
      if (next_pair < pairs.size() && pairs[next_pair].first == i) {
        const Stamped& d = depth[pairs[next_pair].second];
        p.depth = static_cast<int>(d.message);
        p.depth_s = d.t_s;
        ++next_pair;
      } else {
        ++unpaired;
        if (!keep) continue;
      }
      frames_.push_back(p);
    }

    if (info) {
      ForEach(topics_.info, [&](const rosbag::MessageInstance& m) {
        if (has_camera_) return;
        const auto msg = ReadChecked<sensor_msgs::CameraInfo>(m);
        if (!msg) return;
        const std::string error = CameraFromInfo(*msg, &camera_);
        if (!error.empty()) throw IoError(path_ + ": " + topics_.info + ": " + error);
        has_camera_ = true;
      });
    }
    if (separate) {
      mmvo::ImuSamples gyro = ReadImuTopic(topics_.gyro), accel = ReadImuTopic(topics_.accel);
      for (auto& s : gyro) s.has_accel = false;
      for (auto& s : accel) s.has_gyro = false;
      int dropped = 0;
      imu_ = mmvo::MergeImuStreams(gyro, accel, 0.1, &dropped);
      if (dropped > 0) {
        log_->warn("{}: {} gyro sample(s) on {} without accelerometer samples around them left out", path_, dropped,
                   topics_.gyro);
      }
    } else if (imu) {
      imu_ = ReadImuTopic(topics_.imu);
    }
    if (gt) {
      ForEach(topics_.ground_truth, [&](const rosbag::MessageInstance& m) {
        const auto msg = m.instantiate<geometry_msgs::PoseStamped>();
        if (!msg) return;
        const auto& q = msg->pose.orientation;
        const auto& t = msg->pose.position;
        mmvo::StampedPose p;
        p.timestamp_s = StampSeconds(msg->header.stamp);
        p.T_world_cam = mmvo::MakeIsometry(mmvo::Quat(q.w, q.x, q.y, q.z), mmvo::Vec3(t.x, t.y, t.z));
        ground_truth_.push_back(p);
      });
      std::stable_sort(
          ground_truth_.begin(), ground_truth_.end(),
          [](const mmvo::StampedPose& a, const mmvo::StampedPose& b) { return a.timestamp_s < b.timestamp_s; });
    }
    log_->info(
        "{}: rosbag, {} frames ({} colour and {} depth messages{}), {} IMU samples, {} ground-truth poses{}", name_,
        frames_.size(), color.size(), depth.size(),
        unpaired > 0 ? ", " + std::to_string(unpaired) + " colour without depth " + (keep ? "kept" : "dropped") : "",
        imu_.size(), ground_truth_.size(), has_camera_ ? ", camera from " + topics_.info : "");
  }

  std::string path_;
  BagTopics topics_;
  std::shared_ptr<spdlog::logger> log_;
  std::string name_;
  rosbag::Bag bag_;
  std::vector<rosbag::MessageInstance> color_msgs_, depth_msgs_;
  std::vector<Pair> frames_;
  size_t cursor_ = 0;
  mmvo::Trajectory ground_truth_;
  mmvo::ImuSamples imu_;
  mmvo::CameraOptions camera_;
  bool has_camera_ = false;
  bool warned_invalid_depth_ = false;
};

}  // namespace

BagTopics ParseBagTopics(const std::string& spec, const BagTopics& defaults) {
  BagTopics t = defaults;
  std::stringstream items(spec);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) {
      throw mmvo::ConfigError("--topics: '" + item +
                              "' is not KEY=TOPIC (keys: color, depth, info, imu, gyro, accel, gt)");
    }
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (!value.empty() && value[0] != '/') {
      throw mmvo::ConfigError("--topics: " + key + "='" + value + "': a topic name starts with '/'");
    }
    if (key == "color" || key == "colour") {
      t.color = value;
    } else if (key == "depth") {
      t.depth = value;
    } else if (key == "info") {
      t.info = value;
      t.info_required = !value.empty();
    } else if (key == "imu") {
      t.imu = value;
      t.imu_required = !value.empty();
    } else if (key == "gyro") {
      t.gyro = value;
    } else if (key == "accel") {
      t.accel = value;
    } else if (key == "gt") {
      t.ground_truth = value;
      t.ground_truth_required = !value.empty();
    } else {
      throw mmvo::ConfigError("--topics: unknown key '" + key + "' (color, depth, info, imu, gyro, accel, gt)");
    }
  }
  if (t.color.empty() || t.depth.empty()) throw mmvo::ConfigError("--topics: color and depth topics cannot be empty");
  if (t.gyro.empty() != t.accel.empty()) {
    throw mmvo::ConfigError("--topics: gyro and accel name separate IMU streams and come together");
  }
  return t;
}

bool IsBagPath(const std::string& path) { return path.size() > 4 && path.compare(path.size() - 4, 4, ".bag") == 0; }

std::unique_ptr<mmvo::SequenceReader> OpenBagSequence(const std::string& path, const BagTopics& topics,
                                                      const mmvo::DatasetOptions& dataset) {
  return std::make_unique<BagSequenceReader>(path, topics, dataset);
}

}  // namespace mmvo_ros
