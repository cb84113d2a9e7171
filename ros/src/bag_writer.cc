#include "mmvo_ros/bag_writer.h"

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>

#include <filesystem>

#include "mmvo/core/error.h"
#include "mmvo_ros/message_conversion.h"

namespace mmvo_ros {

namespace {

ros::Time BagTime(double t_s, const std::string& path) {
  const ros::Time t = StampFromSeconds(t_s);
  if (t < ros::TIME_MIN) {
    throw mmvo::IoError(path + ": a rosbag cannot hold stamp " + std::to_string(t_s) +
                        " s (stamps must be > 0; set synthetic.start_time_s)");
  }
  return t;
}

}  // namespace

void ApplyRosbagDefaults(mmvo::SyntheticOptions* options) {
  options->fps = 30.0;
  options->depth_scale = kMillimetreDepthUnitsPerMetre;
}

void CheckBagPath(const std::string& path, bool replace) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.size() < 5 || path.compare(path.size() - 4, 4, ".bag") != 0) {
    throw mmvo::InvalidInput("a rosbag's file name ends in .bag, got '" + path + "'");
  }
  if (fs::is_directory(path, ec)) throw mmvo::InvalidInput("'" + path + "' is a folder");
  if (!replace && fs::exists(path, ec)) throw mmvo::InvalidInput("'" + path + "' exists (use --force to replace it)");
}

void WriteRosbag(mmvo::SyntheticSequence& sequence, const std::string& path, const BagWriteOptions& o,
                 const mmvo::WriteProgress& progress) {
  if (!(o.groundtruth_rate_hz >= 0.0)) throw mmvo::InvalidInput("WriteRosbag: groundtruth_rate_hz must be >= 0");
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Write);
    if (o.compress) bag.setCompression(rosbag::compression::LZ4);
    const mmvo::CameraOptions camera = sequence.camera().options();
    mmvo::RgbdFrame frame;
    const int n = sequence.NumFrames();
    for (int i = 0; i < n; ++i) {
      sequence.RenderFrame(i, &frame);
      std_msgs::Header header;
      header.seq = static_cast<uint32_t>(i);
      header.stamp = BagTime(frame.timestamp_s, path);
      header.frame_id = o.camera_frame;
      cv::Mat depth_mm = frame.depth_raw;
      if (frame.depth_scale != kMillimetreDepthUnitsPerMetre) {
        frame.depth_raw.convertTo(depth_mm, CV_16U, kMillimetreDepthUnitsPerMetre / frame.depth_scale);
      }
      bag.write(o.topics.color, header.stamp, ColorMessage(frame.color, header));
      bag.write(o.topics.depth, header.stamp, DepthMessage(depth_mm, header));
      if (!o.topics.info.empty()) bag.write(o.topics.info, header.stamp, InfoFromCamera(camera, header));
      if (progress) progress(i + 1, n);
    }
    if (!o.topics.imu.empty()) {
      for (const mmvo::ImuSample& s : mmvo::ImuAsWritten(sequence.Imu())) {
        const sensor_msgs::Imu m = ImuMessage(s, o.imu_frame);
        bag.write(o.topics.imu, BagTime(s.timestamp_s, path), m);
      }
    }
    if (!o.topics.ground_truth.empty()) {
      uint32_t seq = 0;
      for (const mmvo::StampedPose& p : mmvo::GroundTruthPoses(sequence, o.groundtruth_rate_hz)) {
        const geometry_msgs::PoseStamped m =
            PoseMessage(p.T_world_cam, BagTime(p.timestamp_s, path), o.world_frame, seq++);
        bag.write(o.topics.ground_truth, m.header.stamp, m);
      }
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw mmvo::IoError(path + ": cannot write the rosbag (" + e.what() + ")");
  }
}

mmvo::SequenceLayout RosbagLayout(const BagWriteOptions& options) {
  return {ApplyRosbagDefaults, CheckBagPath,
          [options](mmvo::SyntheticSequence& s, const std::string& path, const mmvo::WriteProgress& progress) {
            WriteRosbag(s, path, options, progress);
          }};
}

}  // namespace mmvo_ros
