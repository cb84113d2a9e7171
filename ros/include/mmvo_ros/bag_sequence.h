// A rosbag (ROS 1, format 2.0) recording as an MMVO sequence: colour, depth and camera_info
// topics, optionally IMU and ground truth, read through the rosbag C++ API.
//
// Opening reads the bag's index and the headers of the image messages (their stamps), the camera
// info, the IMU and ground-truth messages; Next() then reads one colour/depth pair at a time, so a
// recording never sits in memory whole. Colour and depth are paired by header stamp as for TUM
// folders (AssociateTimestamps, dataset.max_association_diff_s, dataset.unpaired_color). Stamps are
// converted exactly as the text readers read decimals (StampSeconds), so a bag and a folder of the
// same recording give the same frame times.
//
// Errors: a file that is not a readable bag is an IoError naming it; a requested topic the bag does
// not have, or one of the wrong message type, is an IoError listing the topics (and types) it has.
// A message that cannot be converted (encoding, size, colour/depth size mismatch) makes its frame
// kCorrupt with a message naming the topic and the stamp.
#pragma once

#include <memory>
#include <string>

#include "mmvo/io/dataset.h"
#include "mmvo/io/sequence.h"

namespace mmvo_ros {

// Topic names. Defaults: the RealSense ROS driver's (aligned depth, united IMU).
struct BagTopics {
  std::string color = "/camera/color/image_raw";                   // sensor_msgs/Image
  std::string depth = "/camera/aligned_depth_to_color/image_raw";  // sensor_msgs/Image
  std::string info = "/camera/color/camera_info";                  // sensor_msgs/CameraInfo
  std::string imu = "/camera/imu";                                 // sensor_msgs/Imu with both parts ("" = none)
  std::string gyro, accel;                                         // separate sensor_msgs/Imu streams instead of `imu`
  std::string ground_truth = "/ground_truth/pose";                 // geometry_msgs/PoseStamped, T_world_cam ("" = none)
  // Set by ParseBagTopics for the names given explicitly: those must exist in the bag. The others
  // are optional (info, imu, ground truth) or required anyway (colour, depth).
  bool info_required = false, imu_required = false, ground_truth_required = false;
};

// "color=/a,depth=/b,info=/c,imu=/d,gyro=/e,accel=/f,gt=/g" over the defaults; an empty value turns
// an optional topic off. Throws mmvo::ConfigError naming the unknown key or the malformed item.
BagTopics ParseBagTopics(const std::string& spec, const BagTopics& defaults = {});

// True for a path ending in ".bag".
bool IsBagPath(const std::string& path);

// Opens `path`. Throws mmvo::IoError / mmvo::ConfigError as described above.
std::unique_ptr<mmvo::SequenceReader> OpenBagSequence(const std::string& path, const BagTopics& topics,
                                                      const mmvo::DatasetOptions& dataset);

}  // namespace mmvo_ros
