// mmvo_node: the MMVO front-end as a ROS 1 node (see ros/include/mmvo_ros/front_end_node.h for its
// topics and parameters). rosrun-free: `mmvo_node [__name:=NAME] [_param:=value ...]`.
#include <ros/ros.h>

#include <exception>
#include <memory>
#include <opencv2/core/utility.hpp>

#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo_ros/front_end_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "mmvo_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<mmvo_ros::FrontEndNode> node;
  try {
    mmvo::SetLogLevel("warn");
    const mmvo_ros::FrontEndParams params = mmvo_ros::FrontEndParams::FromRos(pnh);
    if (params.opencv_threads >= 0) cv::setNumThreads(params.opencv_threads);
    node = std::make_unique<mmvo_ros::FrontEndNode>(nh, pnh, params);
  } catch (const mmvo::Error& e) {
    ROS_FATAL_STREAM("mmvo_node: " << e.what());
    return 2;
  }
  // One thread for every callback, in arrival order (images, camera info, IMU, the diagnostics
  // timer): they only convert and hand over; tracking runs on the node's own threads.
  ros::spin();
  node.reset();  // the frames in flight are finished and published
  return 0;
}
