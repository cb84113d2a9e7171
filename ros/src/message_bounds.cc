#include "message_bounds.h"

namespace mmvo_ros::detail {
namespace {

// A cursor over the serialized bytes; the first field that does not fit is kept in `error`.
class Walk {
 public:
  Walk(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  void Skip(size_t n, const char* field) {
    if (!ok()) return;
    if (n > size_ - pos_) {
      error_ = std::string(field) + ": " + std::to_string(n) + " bytes, " + std::to_string(size_ - pos_) + " left";
      return;
    }
    pos_ += n;
  }
  uint32_t U32(const char* field) {
    if (!ok()) return 0;
    if (size_ - pos_ < 4) {
      Skip(4, field);
      return 0;
    }
    const uint8_t* p = data_ + pos_;
    pos_ += 4;
    return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
           static_cast<uint32_t>(p[3]) << 24;
  }
  void String(const char* field) { Skip(U32(field), field); }
  // A variable-length array of `element` -byte elements.
  void Array(size_t element, const char* field) {
    const uint64_t n = U32(field);
    if (!ok()) return;
    if (n * element > size_ - pos_) {
      error_ = std::string(field) + ": " + std::to_string(n) + " elements of " + std::to_string(element) + " bytes, " +
               std::to_string(size_ - pos_) + " bytes left";
      return;
    }
    pos_ += static_cast<size_t>(n * element);
  }
  void Header() {
    Skip(4, "header.seq");
    Skip(8, "header.stamp");
    String("header.frame_id");
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  std::string error_;
};

}  // namespace

std::string CheckArrayLengths(const std::string& datatype, const uint8_t* data, size_t size) {
  Walk w(data, size);
  if (datatype == "sensor_msgs/Image") {
    w.Header();
    w.Skip(8, "height, width");
    w.String("encoding");
    w.Skip(1, "is_bigendian");
    w.Skip(4, "step");
    w.Array(1, "data");
  } else if (datatype == "sensor_msgs/CameraInfo") {
    w.Header();
    w.Skip(8, "height, width");
    w.String("distortion_model");
    w.Array(8, "D");
  }
  return w.error();
}

}  // namespace mmvo_ros::detail
