// Writes a synthetic sequence as a rosbag, the way a RealSense driver records it: colour `bgr8`,
// aligned depth `16UC1` in millimetres, camera_info with every frame, a united sensor_msgs/Imu
// stream (IMU frame = camera frame) and the ground truth as geometry_msgs/PoseStamped (T_world_cam)
// at SequenceWriteOptions::groundtruth_rate_hz. Colour and depth share the colour stamp.
//
// The bag carries exactly what the IndoorMCD folder layout of the same sequence carries (frame stamps
// in nanoseconds, IMU samples as imu.txt holds them, millimetre depth), so that the two replay to the
// identical trajectory.
#pragma once

#include <string>

#include "mmvo/synth/sequence_writer.h"
#include "mmvo/synth/synthetic_options.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo_ros/bag_sequence.h"

namespace mmvo_ros {

struct BagWriteOptions {
  BagTopics topics;  // colour, depth, info, imu, ground truth topics
  std::string camera_frame = "camera_color_optical_frame";
  std::string imu_frame = "camera_color_optical_frame";  // the simulated IMU is in the camera frame
  std::string world_frame = "world";
  double groundtruth_rate_hz = 100.0;  // 0 = one pose per frame
  bool compress = false;               // LZ4 chunks
};

// The layout defaults of a bag: 30 Hz, millimetre depth (what a RealSense records).
void ApplyRosbagDefaults(mmvo::SyntheticOptions* options);

// Whether `path` can take a bag: a name ending in .bag, not a folder, not an existing file unless
// `replace`. Throws mmvo::InvalidInput naming it otherwise.
void CheckBagPath(const std::string& path, bool replace);

// Renders every frame and writes the bag to `path` (replaced if it exists). Throws mmvo::IoError
// naming the file when it cannot be written.
void WriteRosbag(mmvo::SyntheticSequence& sequence, const std::string& path, const BagWriteOptions& options = {},
                 const mmvo::WriteProgress& progress = {});

// The bag as one of mmvo_synth's layouts (mmvo::SequenceLayout): the defaults, CheckBagPath, and
// WriteRosbag with `options`.
mmvo::SequenceLayout RosbagLayout(const BagWriteOptions& options);

}  // namespace mmvo_ros
