// Conversions between ROS 1 messages and MMVO's frame, camera and IMU types (REP 103 / 118).
//
// Images: colour `bgr8`, `rgb8`, `mono8`, `bgra8`, `rgba8` (8-bit, converted to BGR); depth `16UC1`
// in millimetres (REP 118; raw units kept, 1000 per metre) or `32FC1` in metres (stored as raw units
// of kFloatDepthUnitsPerMetre; NaN, infinite, non-positive and out-of-range depths become 0, "no
// measurement"). Each message is checked before its data is touched: encoding, step >= width * pixel
// size, data size >= step * height, big-endian 16-bit depth is byte-swapped. A failure is a message
// naming the encoding or size, never an exception.
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/tracking/frame_processor.h"

namespace mmvo_ros {

// 32FC1 depth is stored as 16-bit raw depth with this many units per metre (TUM's; up to 13.1 m).
constexpr double kFloatDepthUnitsPerMetre = 5000.0;
// 16UC1 depth is millimetres (REP 118).
constexpr double kMillimetreDepthUnitsPerMetre = 1000.0;

// Seconds of a ROS stamp as the nearest double to the exact decimal sec.nsec: the value the text
// readers (TUM lists, IMU files) get for the same instant written with up to 9 decimals.
double StampSeconds(const ros::Time& stamp);
// The ROS stamp nearest to `t_s` (>= 0), rounded to the nanosecond.
ros::Time StampFromSeconds(double t_s);

// Colour image -> CV_8UC3 BGR (a copy). Returns "" on success, else what is wrong.
std::string ColorFromMessage(const sensor_msgs::Image& msg, cv::Mat* bgr);
// Depth image -> CV_16UC1 raw depth (a copy) and its units per metre. Returns "" or the problem.
// `invalid` (optional) counts the 32FC1 pixels that were NaN, infinite, negative or out of range.
std::string DepthFromMessage(const sensor_msgs::Image& msg, cv::Mat* raw, double* units_per_metre,
                             int* invalid = nullptr);

// Colour image message of `bgr` (CV_8UC3) or raw depth (CV_16UC1, millimetres) with `header`.
sensor_msgs::Image ColorMessage(const cv::Mat& bgr, const std_msgs::Header& header);
sensor_msgs::Image DepthMessage(const cv::Mat& depth_mm, const std_msgs::Header& header);

// CameraInfo -> pinhole camera with Brown–Conrady distortion: `plumb_bob` (5 coefficients),
// `rational_polynomial` whose extra coefficients are 0, or no coefficients at all (an unset model).
// K must be a finite pinhole matrix (fx, fy > 0). Returns "" or the problem.
std::string CameraFromInfo(const sensor_msgs::CameraInfo& info, mmvo::CameraOptions* camera);
sensor_msgs::CameraInfo InfoFromCamera(const mmvo::CameraOptions& camera, const std_msgs::Header& header);

// sensor_msgs/Imu -> ImuSample (gyro and accelerometer; a part whose covariance[0] is -1 is
// "not provided", REP 145). Values are copied as they are; the tracker's IMU stream checks them.
mmvo::ImuSample ImuFromMessage(const sensor_msgs::Imu& msg);
sensor_msgs::Imu ImuMessage(const mmvo::ImuSample& sample, const std::string& frame_id);

// Pose covariance as nav_msgs/Odometry wants it (x, y, z, rotation about the fixed X, Y, Z axes of
// the parent frame, row-major 6x6) from the tracker's camera-frame covariance (FrameResult::
// covariance_cam): for a perturbation in the camera frame, position and orientation errors are the
// same vectors rotated by R_origin_cam.
boost::array<double, 36> OdometryCovariance(const mmvo::Isometry3& T_origin_cam,
                                            const Eigen::Matrix<double, 6, 6>& covariance_cam);

// A tracked frame as nav_msgs/Odometry (pose T_origin_cam in `origin_frame`, child `camera_frame`,
// covariance as above; twist unknown: its covariance[0] is -1), as a transform origin -> camera,
// and as a PoseStamped (keyframes: header.seq = the frame index).
nav_msgs::Odometry OdometryMessage(const mmvo::FrameResult& r, const ros::Time& stamp, const std::string& origin_frame,
                                   const std::string& camera_frame);
// A link between origins (FrameResult::link) as nav_msgs/Odometry: pose T_A_B with header.frame_id
// `<origin_frame>_<A>` and child_frame_id `<origin_frame>_<B>`, header.seq the keyframe of B that
// found it, covariance as OdometryCovariance of T_A_B (the link's is a perturbation in B's axes);
// twist unknown (covariance[0] = -1).
nav_msgs::Odometry LinkMessage(const mmvo::OriginLink& link, const ros::Time& stamp, const std::string& origin_frame);
geometry_msgs::TransformStamped TransformMessage(const mmvo::Isometry3& T_origin_cam, const ros::Time& stamp,
                                                 const std::string& origin_frame, const std::string& camera_frame);
geometry_msgs::PoseStamped PoseMessage(const mmvo::Isometry3& T, const ros::Time& stamp, const std::string& frame,
                                       uint32_t seq);

}  // namespace mmvo_ros
