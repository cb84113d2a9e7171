// The MMVO front-end as a ROS 1 node (mmvo_node): colour + depth (+ camera_info, + IMU) in,
// odometry, tf, keyframes, state and diagnostics out, with the tracker in the real-time arrangement
// of LiveTracking (policy `latest`: a frame arriving while the tracker is busy is dropped and
// counted; nothing queues up).
//
// Topics (names relative to the node handles; defaults follow the RealSense ROS driver):
//   in   ~color_topic  /camera/color/image_raw                   sensor_msgs/Image bgr8|rgb8|mono8|bgra8|rgba8
//        ~depth_topic  /camera/aligned_depth_to_color/image_raw  sensor_msgs/Image 16UC1 [mm] | 32FC1 [m]
//        ~info_topic   /camera/color/camera_info                 sensor_msgs/CameraInfo (unless ~camera)
//        ~imu_topic    /camera/imu                               sensor_msgs/Imu ("" = none)
//   out  ~odometry     nav_msgs/Odometry: T_origin_cam, covariance from CME (camera-frame error
//                      rotated into the origin's axes), twist unknown
//        /tf           ~origin_frame -> ~camera_frame (default: the colour images' frame_id)
//        ~keyframe     geometry_msgs/PoseStamped of each new keyframe (header.seq = its frame index)
//        ~state        std_msgs/String "tracking|predicted|lost <origin id> <frame index>" (latched)
//        /diagnostics  diagnostic_msgs/DiagnosticArray every ~diagnostics_period_s: frames, dropped,
//                      skipped (bad input), latency mean/p95/max, per-stage mean times, the time
//                      budget's choices (budget_ms, feature_scale_mean, frames_with_<detector>)
// Parameters: ~config (name or file, default full_map), ~set (list of "KEY=VALUE" overrides, or
// one string "KEY=VALUE;KEY=VALUE" as the command line's _set:= gives it),
// ~camera (calibration file or name; default: camera_info), ~policy (latest | queue), ~imu_wait_ms,
// ~sync_slop_s (colour/depth pairing, default 0.02), ~queue_size, ~publish_tf, ~trajectory_out
// (TUM file written as poses come, "" = none), ~opencv_threads (worker threads of OpenCV's parallel
// loops; 0: none, -1: OpenCV's default).
//
// Bad input on the wire (unsupported encoding, colour/depth size mismatch, images of another size
// than the camera, no camera_info yet, stamps going backwards, depth with no valid pixel) is a
// named, rate-limited warning and the frame is skipped (counted); the node keeps running.
#pragma once

#include <ros/node_handle.h>

#include <memory>
#include <string>
#include <vector>

namespace mmvo_ros {

struct FrontEndParams {
  std::string config = "full_map";
  std::vector<std::string> overrides;
  std::string camera;
  std::string color_topic = "/camera/color/image_raw";
  std::string depth_topic = "/camera/aligned_depth_to_color/image_raw";
  std::string info_topic = "/camera/color/camera_info";
  std::string imu_topic = "/camera/imu";
  std::string origin_frame = "mmvo_origin";
  std::string camera_frame;  // "" = the colour images' frame_id
  std::string policy = "latest";
  double imu_wait_ms = 50.0;
  double sync_slop_s = 0.02;
  int queue_size = 10;
  bool publish_tf = true;
  double diagnostics_period_s = 1.0;
  std::string trajectory_out;
  int opencv_threads = -1;

  // From the private node handle (~name); throws mmvo::ConfigError naming the parameter.
  static FrontEndParams FromRos(const ros::NodeHandle& private_nh);
  void Validate() const;
};

class FrontEndNode {
 public:
  // Subscribes and advertises; the tracker starts with the first camera_info (or at once with
  // ~camera). Throws mmvo::Error for a bad configuration or camera file.
  FrontEndNode(ros::NodeHandle nh, ros::NodeHandle private_nh, const FrontEndParams& params);
  ~FrontEndNode();  // stops the tracker after the frames in flight
  FrontEndNode(const FrontEndNode&) = delete;
  FrontEndNode& operator=(const FrontEndNode&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mmvo_ros
