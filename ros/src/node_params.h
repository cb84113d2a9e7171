// Internal: reading the node's private parameters with their types checked. roscpp's nh.param
// replaces a value of the wrong type (`_queue_size:=many`) by the default in silence; here it is a
// ConfigError naming the parameter and the type expected, which mmvo_node reports as [FATAL].
#pragma once

#include <ros/ros.h>

#include <sstream>
#include <string>
#include <type_traits>

#include "mmvo/core/error.h"

namespace mmvo_ros {
namespace node_params {

inline const char* Expected(const int*) { return "an integer"; }
inline const char* Expected(const double*) { return "a number"; }
inline const char* Expected(const bool*) { return "true or false"; }
inline const char* Expected(const std::string*) { return "a string"; }

// What a parameter server value is, for the message: its type and, for a scalar, its text.
inline std::string Describe(const XmlRpc::XmlRpcValue& v) {
  XmlRpc::XmlRpcValue copy = v;
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeString:
      return "the string '" + static_cast<std::string>(copy) + "'";
    case XmlRpc::XmlRpcValue::TypeInt:
      return "the integer " + std::to_string(static_cast<int>(copy));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return "the number " + std::to_string(static_cast<double>(copy));
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(copy) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a map";
    default:
      return "a value of another type";
  }
}

// A parameter that is set must have the type asked for. Numbers and booleans given for a string
// are taken as their text (`_origin_frame:=1`).
template <typename T>
inline T Param(const ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  if (!nh.hasParam(name)) return fallback;
  T value = fallback;
  if (nh.getParam(name, value)) return value;
  XmlRpc::XmlRpcValue raw;
  nh.getParam(name, raw);
  if constexpr (std::is_same_v<T, std::string>) {
    if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt) return std::to_string(static_cast<int>(raw));
    if (raw.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      std::ostringstream os;
      os << static_cast<double>(raw);
      return os.str();
    }
    if (raw.getType() == XmlRpc::XmlRpcValue::TypeBoolean) return static_cast<bool>(raw) ? "true" : "false";
  }
  throw mmvo::ConfigError("~" + name + ": must be " + Expected(static_cast<const T*>(nullptr)) + ", got " +
                          Describe(raw));
}

}  // namespace node_params
}  // namespace mmvo_ros
