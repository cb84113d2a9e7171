// Array lengths of serialized ROS messages, checked before deserialisation. Internal to the ROS
// adapter (bag_sequence.cc).
//
// roscpp's deserialiser resizes a variable-length array to the length the message states before it
// checks that the bytes are there: a damaged length in a bag (CameraInfo's D, an Image's data)
// became a 2.7 GB allocation (fuzz target `rosbag`). Strings are safe (their bytes are checked
// first), fixed-size arrays too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace mmvo_ros::detail {

// For the message types whose layout has variable-length arrays of fixed-size elements
// (sensor_msgs/Image, sensor_msgs/CameraInfo), walks the serialized bytes and returns what does not
// fit ("data: 335544320 elements of 8 bytes, 120 bytes left"), or "" when every field fits. Other
// types return "".
std::string CheckArrayLengths(const std::string& datatype, const uint8_t* data, size_t size);

}  // namespace mmvo_ros::detail
