#include "mmvo_ros/message_conversion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "mmvo/io/dataset.h"

namespace mmvo_ros {

namespace {

std::string Dims(const sensor_msgs::Image& m) { return std::to_string(m.width) + "x" + std::to_string(m.height); }

// Checks step and data size for `bytes_per_pixel`; "" when the buffer holds the whole image.
std::string CheckLayout(const sensor_msgs::Image& m, size_t bytes_per_pixel) {
  if (m.width == 0 || m.height == 0) return "empty image (" + Dims(m) + ")";
  const uint64_t row = static_cast<uint64_t>(m.width) * bytes_per_pixel;
  if (m.step < row) {
    return "step " + std::to_string(m.step) + " is shorter than a row (" + std::to_string(row) + " bytes for " +
           std::to_string(m.width) + " " + m.encoding + " pixels)";
  }
  const uint64_t need = static_cast<uint64_t>(m.step) * m.height;
  if (m.data.size() < need) {
    return "data holds " + std::to_string(m.data.size()) + " bytes, " + Dims(m) + " " + m.encoding + " with step " +
           std::to_string(m.step) + " needs " + std::to_string(need);
  }
  return "";
}

cv::Mat Wrap(const sensor_msgs::Image& m, int type) {
  return cv::Mat(static_cast<int>(m.height), static_cast<int>(m.width), type, const_cast<uint8_t*>(m.data.data()),
                 m.step);
}

}  // namespace

double StampSeconds(const ros::Time& stamp) {
  return mmvo::NanosecondsToSeconds(static_cast<uint64_t>(stamp.sec) * 1000000000u + stamp.nsec);
}

ros::Time StampFromSeconds(double t_s) {
  if (!(t_s >= 0.0) || !std::isfinite(t_s)) return ros::Time(0, 0);
  const long long ns = std::llround(t_s * 1e9);
  return ros::Time(static_cast<uint32_t>(ns / 1000000000LL), static_cast<uint32_t>(ns % 1000000000LL));
}

std::string ColorFromMessage(const sensor_msgs::Image& m, cv::Mat* bgr) {
  struct Form {
    const char* name;
    int type;
    int code;  // cv::cvtColor code to BGR, -1 = copy
  };
  static const Form forms[] = {{"bgr8", CV_8UC3, -1},
                               {"rgb8", CV_8UC3, cv::COLOR_RGB2BGR},
                               {"mono8", CV_8UC1, cv::COLOR_GRAY2BGR},
                               {"bgra8", CV_8UC4, cv::COLOR_BGRA2BGR},
                               {"rgba8", CV_8UC4, cv::COLOR_RGBA2BGR}};
  for (const Form& f : forms) {
    if (m.encoding != f.name) continue;
    const std::string layout = CheckLayout(m, static_cast<size_t>(CV_ELEM_SIZE(f.type)));
    if (!layout.empty()) return "colour image: " + layout;
    const cv::Mat view = Wrap(m, f.type);
    if (f.code < 0) {
      view.copyTo(*bgr);
    } else {
      cv::cvtColor(view, *bgr, f.code);
    }
    return "";
  }
  return "colour image: unsupported encoding '" + m.encoding + "' (bgr8, rgb8, mono8, bgra8, rgba8)";
}

std::string DepthFromMessage(const sensor_msgs::Image& m, cv::Mat* raw, double* units_per_metre, int* invalid) {
  if (invalid) *invalid = 0;
  if (m.encoding == "16UC1" || m.encoding == "mono16") {
    const std::string layout = CheckLayout(m, 2);
    if (!layout.empty()) return "depth image: " + layout;
    if ((m.step % 2) != 0)
      return "depth image: step " + std::to_string(m.step) + " is not a whole number of 16-bit pixels";
    Wrap(m, CV_16UC1).copyTo(*raw);
    if (m.is_bigendian) {
      for (int v = 0; v < raw->rows; ++v) {
        uint16_t* row = raw->ptr<uint16_t>(v);
        for (int u = 0; u < raw->cols; ++u) row[u] = static_cast<uint16_t>((row[u] >> 8) | (row[u] << 8));
      }
    }
    *units_per_metre = kMillimetreDepthUnitsPerMetre;
    return "";
  }
  if (m.encoding == "32FC1") {
    const std::string layout = CheckLayout(m, 4);
    if (!layout.empty()) return "depth image: " + layout;
    if ((m.step % 4) != 0)
      return "depth image: step " + std::to_string(m.step) + " is not a whole number of float pixels";
    raw->create(static_cast<int>(m.height), static_cast<int>(m.width), CV_16UC1);
    const double max_m = 65535.0 / kFloatDepthUnitsPerMetre;
    int bad = 0;
    for (int v = 0; v < raw->rows; ++v) {
      const uint8_t* src = m.data.data() + static_cast<size_t>(v) * m.step;
      uint16_t* dst = raw->ptr<uint16_t>(v);
      for (int u = 0; u < raw->cols; ++u) {
        float d;
        std::memcpy(&d, src + 4 * static_cast<size_t>(u), 4);
        if (m.is_bigendian) {
          uint32_t b;
          std::memcpy(&b, &d, 4);
          b = __builtin_bswap32(b);
          std::memcpy(&d, &b, 4);
        }
        if (std::isfinite(d) && d > 0.0f && d <= max_m) {
          dst[u] = static_cast<uint16_t>(std::lround(d * kFloatDepthUnitsPerMetre));
        } else {
          dst[u] = 0;
          // 0 and NaN are how drivers say "no measurement"; the rest is wrong data.
          if (!(d == 0.0f || std::isnan(d))) ++bad;
        }
      }
    }
    if (invalid) *invalid = bad;
    *units_per_metre = kFloatDepthUnitsPerMetre;
    return "";
  }
  return "depth image: unsupported encoding '" + m.encoding + "' (16UC1 in millimetres or 32FC1 in metres, REP 118)";
}

namespace {

// A dense copy of `image` (rows without padding) as an Image message of `encoding`.
sensor_msgs::Image ImageMessage(const cv::Mat& image, const char* encoding, const std_msgs::Header& header) {
  sensor_msgs::Image m;
  m.header = header;
  m.height = static_cast<uint32_t>(image.rows);
  m.width = static_cast<uint32_t>(image.cols);
  m.encoding = encoding;
  m.is_bigendian = 0;
  m.step = static_cast<uint32_t>(image.cols * image.elemSize());
  m.data.resize(static_cast<size_t>(m.step) * m.height);
  for (int v = 0; v < image.rows; ++v) std::memcpy(&m.data[static_cast<size_t>(v) * m.step], image.ptr(v), m.step);
  return m;
}

}  // namespace

sensor_msgs::Image ColorMessage(const cv::Mat& bgr, const std_msgs::Header& header) {
  return ImageMessage(bgr, "bgr8", header);
}

sensor_msgs::Image DepthMessage(const cv::Mat& depth_mm, const std_msgs::Header& header) {
  return ImageMessage(depth_mm, "16UC1", header);
}

std::string CameraFromInfo(const sensor_msgs::CameraInfo& info, mmvo::CameraOptions* camera) {
  const auto& K = info.K;
  for (double k : K) {
    if (!std::isfinite(k)) return "camera_info: K has a non-finite entry";
  }
  if (!(K[0] > 0.0) || !(K[4] > 0.0) || K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0) {
    return "camera_info: K is not a pinhole matrix [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0";
  }
  if (info.width == 0 || info.height == 0) return "camera_info: width and height must be set";
  const std::string& model = info.distortion_model;
  const auto& D = info.D;
  for (double d : D) {
    if (!std::isfinite(d)) return "camera_info: D has a non-finite coefficient";
  }
  // Another model (RealSense's inverse_brown_conrady, equidistant, ...) is only usable without
  // distortion, which is how RealSense drivers publish the colour stream.
  const bool brown = model == "plumb_bob" || model == "rational_polynomial" || model.empty();
  bool all_zero = true;
  for (double d : D) all_zero = all_zero && d == 0.0;
  if (!brown && !all_zero) {
    return "camera_info: distortion model '" + model +
           "' with non-zero coefficients is not supported (plumb_bob, or rational_polynomial with zero k4-k6)";
  }
  for (size_t i = 5; i < D.size(); ++i) {
    if (D[i] != 0.0) {
      return "camera_info: distortion coefficient " + std::to_string(i) + " of '" + model +
             "' is not zero; MMVO's camera model has k1, k2, p1, p2, k3 only";
    }
  }
  mmvo::CameraOptions c;
  c.name = info.header.frame_id.empty() ? "camera_info" : info.header.frame_id;
  c.width = static_cast<int>(info.width);
  c.height = static_cast<int>(info.height);
  c.fx = K[0];
  c.skew = K[1];
  c.cx = K[2];
  c.fy = K[4];
  c.cy = K[5];
  double* coeff[] = {&c.k1, &c.k2, &c.p1, &c.p2, &c.k3};
  for (size_t i = 0; i < 5 && i < D.size(); ++i) *coeff[i] = D[i];
  c.depth_scale = kMillimetreDepthUnitsPerMetre;
  try {
    c.Validate();
  } catch (const std::exception& e) {
    return std::string("camera_info: ") + e.what();
  }
  *camera = c;
  return "";
}

sensor_msgs::CameraInfo InfoFromCamera(const mmvo::CameraOptions& c, const std_msgs::Header& header) {
  sensor_msgs::CameraInfo info;
  info.header = header;
  info.width = static_cast<uint32_t>(c.width);
  info.height = static_cast<uint32_t>(c.height);
  info.distortion_model = "plumb_bob";
  info.D = {c.k1, c.k2, c.p1, c.p2, c.k3};
  info.K = {c.fx, c.skew, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.P = {c.fx, c.skew, c.cx, 0.0, 0.0, c.fy, c.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

mmvo::ImuSample ImuFromMessage(const sensor_msgs::Imu& m) {
  mmvo::ImuSample s;
  s.timestamp_s = StampSeconds(m.header.stamp);
  s.has_gyro = m.angular_velocity_covariance[0] != -1.0;
  s.has_accel = m.linear_acceleration_covariance[0] != -1.0;
  if (s.has_gyro) s.gyro_rad_s = mmvo::Vec3(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z);
  if (s.has_accel) {
    s.accel_m_s2 = mmvo::Vec3(m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z);
  }
  return s;
}

sensor_msgs::Imu ImuMessage(const mmvo::ImuSample& s, const std::string& frame_id) {
  sensor_msgs::Imu m;
  m.header.stamp = StampFromSeconds(s.timestamp_s);
  m.header.frame_id = frame_id;
  m.orientation_covariance[0] = -1.0;  // no orientation estimate
  if (s.has_gyro) {
    m.angular_velocity.x = s.gyro_rad_s.x();
    m.angular_velocity.y = s.gyro_rad_s.y();
    m.angular_velocity.z = s.gyro_rad_s.z();
  } else {
    m.angular_velocity_covariance[0] = -1.0;
  }
  if (s.has_accel) {
    m.linear_acceleration.x = s.accel_m_s2.x();
    m.linear_acceleration.y = s.accel_m_s2.y();
    m.linear_acceleration.z = s.accel_m_s2.z();
  } else {
    m.linear_acceleration_covariance[0] = -1.0;
  }
  return m;
}

boost::array<double, 36> OdometryCovariance(const mmvo::Isometry3& T_origin_cam,
                                            const Eigen::Matrix<double, 6, 6>& covariance_cam) {
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.topLeftCorner<3, 3>() = T_origin_cam.linear();
  M.bottomRightCorner<3, 3>() = T_origin_cam.linear();
  const Eigen::Matrix<double, 6, 6> C = M * covariance_cam * M.transpose();
  boost::array<double, 36> out;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) out[static_cast<size_t>(6 * i + j)] = C(i, j);
  }
  return out;
}

namespace {

void FillPose(const mmvo::Isometry3& T, geometry_msgs::Pose* pose) {
  const mmvo::Vec3 t = T.translation();
  const mmvo::Quat q(T.linear());
  pose->position.x = t.x();
  pose->position.y = t.y();
  pose->position.z = t.z();
  pose->orientation.x = q.x();
  pose->orientation.y = q.y();
  pose->orientation.z = q.z();
  pose->orientation.w = q.w();
}

}  // namespace

nav_msgs::Odometry OdometryMessage(const mmvo::FrameResult& r, const ros::Time& stamp, const std::string& origin_frame,
                                   const std::string& camera_frame) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp;
  m.header.seq = static_cast<uint32_t>(std::max(r.frame_index, 0));
  m.header.frame_id = origin_frame;
  m.child_frame_id = camera_frame;
  FillPose(r.T_origin_cam, &m.pose.pose);
  m.pose.covariance = OdometryCovariance(r.T_origin_cam, r.covariance_cam);
  m.twist.covariance[0] = -1.0;  // no twist estimate
  return m;
}

nav_msgs::Odometry LinkMessage(const mmvo::OriginLink& link, const ros::Time& stamp, const std::string& origin_frame) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp;
  m.header.seq = static_cast<uint32_t>(link.frame_index);
  m.header.frame_id = origin_frame + "_" + std::to_string(link.to_origin);
  m.child_frame_id = origin_frame + "_" + std::to_string(link.from_origin);
  FillPose(link.T_to_from, &m.pose.pose);
  m.pose.covariance = OdometryCovariance(link.T_to_from, link.covariance);
  m.twist.covariance[0] = -1.0;
  return m;
}

geometry_msgs::TransformStamped TransformMessage(const mmvo::Isometry3& T_origin_cam, const ros::Time& stamp,
                                                 const std::string& origin_frame, const std::string& camera_frame) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = origin_frame;
  m.child_frame_id = camera_frame;
  const mmvo::Vec3 t = T_origin_cam.translation();
  const mmvo::Quat q(T_origin_cam.linear());
  m.transform.translation.x = t.x();
  m.transform.translation.y = t.y();
  m.transform.translation.z = t.z();
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  m.transform.rotation.w = q.w();
  return m;
}

geometry_msgs::PoseStamped PoseMessage(const mmvo::Isometry3& T, const ros::Time& stamp, const std::string& frame,
                                       uint32_t seq) {
  geometry_msgs::PoseStamped m;
  m.header.stamp = stamp;
  m.header.seq = seq;
  m.header.frame_id = frame;
  FillPose(T, &m.pose);
  return m;
}

}  // namespace mmvo_ros
