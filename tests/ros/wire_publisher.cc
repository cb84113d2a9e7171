// Test helper for the bad-input test: publishes, on mmvo_node's default topics, frames that must
// be skipped with a named warning — two frames before any camera_info, an unsupported colour
// encoding, colour and depth of different sizes, images of another size than the camera, a
// stamp going backwards, depth with no valid pixel, a camera_info that changes or is absurd — and then GOOD rendered
// frames, which must be tracked. Waits for a subscriber first.
//   mmvo_test_wire_publisher GOOD
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <opencv2/core/utility.hpp>

#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo_ros/message_conversion.h"

namespace {

std_msgs::Header At(double t) {
  std_msgs::Header h;
  h.stamp = mmvo_ros::StampFromSeconds(t);
  h.frame_id = "camera_color_optical_frame";
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "mmvo_wire_publisher", ros::init_options::AnonymousName);
  // As for the C++ tests (tests/common/test_support.cc): 0 keeps OpenCV's TBB pool, which
  // ThreadSanitizer cannot see into, out of the rendering.
  if (const char* n = std::getenv("MMVO_TEST_OPENCV_THREADS")) cv::setNumThreads(std::atoi(n));
  const int good = argc > 1 ? std::atoi(argv[1]) : 5;
  ros::NodeHandle nh;
  ros::Publisher color = nh.advertise<sensor_msgs::Image>("/camera/color/image_raw", 50);
  ros::Publisher depth = nh.advertise<sensor_msgs::Image>("/camera/aligned_depth_to_color/image_raw", 50);
  ros::Publisher info = nh.advertise<sensor_msgs::CameraInfo>("/camera/color/camera_info", 5);
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() &&
         (color.getNumSubscribers() == 0 || depth.getNumSubscribers() == 0 || info.getNumSubscribers() == 0)) {
    if ((ros::WallTime::now() - start).toSec() > 30) return 1;
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(0.5).sleep();

  mmvo::SyntheticOptions o;
  o.frames = good;
  o.depth_scale = 1000.0;
  mmvo::SyntheticSequence sequence(o);
  const mmvo::CameraOptions camera = sequence.camera().options();
  mmvo::RgbdFrame f;
  sequence.RenderFrame(0, &f);
  const auto pause = [] { ros::WallDuration(0.15).sleep(); };
  const auto pair = [&](const sensor_msgs::Image& c, const sensor_msgs::Image& d) {
    color.publish(c);
    depth.publish(d);
    pause();
  };
  double t = 500.0;
  // 1. Two frames before the camera is known: the first is replaced by the second ("waiting").
  pair(mmvo_ros::ColorMessage(f.color, At(t)), mmvo_ros::DepthMessage(f.depth_raw, At(t)));
  t += 0.1;
  pair(mmvo_ros::ColorMessage(f.color, At(t)), mmvo_ros::DepthMessage(f.depth_raw, At(t)));
  info.publish(mmvo_ros::InfoFromCamera(camera, At(t)));
  pause();
  // 2. An encoding MMVO does not read.
  t += 0.1;
  sensor_msgs::Image bayer = mmvo_ros::ColorMessage(f.color, At(t));
  bayer.encoding = "bayer_rggb8";
  pair(bayer, mmvo_ros::DepthMessage(f.depth_raw, At(t)));
  // 3. Depth of another size than colour.
  t += 0.1;
  cv::Mat small_depth(f.depth_raw, cv::Rect(0, 0, 320, 240));
  pair(mmvo_ros::ColorMessage(f.color, At(t)), mmvo_ros::DepthMessage(small_depth.clone(), At(t)));
  // 4. Both images of another size than the camera.
  t += 0.1;
  cv::Mat small_color(f.color, cv::Rect(0, 0, 320, 240));
  pair(mmvo_ros::ColorMessage(small_color.clone(), At(t)), mmvo_ros::DepthMessage(small_depth.clone(), At(t)));
  // 5. Depth without a single valid pixel (32FC1, all NaN).
  t += 0.1;
  sensor_msgs::Image nan_depth = mmvo_ros::DepthMessage(f.depth_raw, At(t));
  nan_depth.encoding = "32FC1";
  nan_depth.step = static_cast<uint32_t>(f.depth_raw.cols * 4);
  nan_depth.data.resize(static_cast<size_t>(nan_depth.step) * nan_depth.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i + 4 <= nan_depth.data.size(); i += 4) std::memcpy(&nan_depth.data[i], &nan, 4);
  pair(mmvo_ros::ColorMessage(f.color, At(t)), nan_depth);
  // 6. Good frames, then one whose stamp goes backwards, then the rest.
  for (int i = 0; i < good && ros::ok(); ++i) {
    sequence.RenderFrame(i, &f);
    t += 0.1;
    pair(mmvo_ros::ColorMessage(f.color, At(t)), mmvo_ros::DepthMessage(f.depth_raw, At(t)));
    if (i == 1) pair(mmvo_ros::ColorMessage(f.color, At(t - 0.05)), mmvo_ros::DepthMessage(f.depth_raw, At(t - 0.05)));
  }
  // 7. A calibration that changes only in its skew (the node compares cameras as a whole), and one
  // with an absurd focal length.
  mmvo::CameraOptions skewed = camera;
  skewed.skew = 0.5;
  info.publish(mmvo_ros::InfoFromCamera(skewed, At(t)));
  pause();
  sensor_msgs::CameraInfo absurd = mmvo_ros::InfoFromCamera(camera, At(t));
  absurd.K[0] = 1e-30;
  info.publish(absurd);
  ros::WallDuration(1.0).sleep();
  return 0;
}
