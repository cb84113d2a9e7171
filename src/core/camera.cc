#include "mmvo/core/camera.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "mmvo/core/error.h"

namespace mmvo {

void CameraOptions::Visit(OptionVisitor& v) {
  v.Field("name", &name, "camera name");
  v.Field("width", &width, "image width [px]", Range::Closed(1, 100000));
  v.Field("height", &height, "image height [px]", Range::Closed(1, 100000));
  v.Field("fx", &fx, "focal length x [px]", Range::Positive());
  v.Field("fy", &fy, "focal length y [px]", Range::Positive());
  v.Field("cx", &cx, "principal point x [px]");
  v.Field("cy", &cy, "principal point y [px]");
  v.Field("skew", &skew, "axis skew [px]");
  v.Field("k1", &k1, "radial distortion k1");
  v.Field("k2", &k2, "radial distortion k2");
  v.Field("p1", &p1, "tangential distortion p1");
  v.Field("p2", &p2, "tangential distortion p2");
  v.Field("k3", &k3, "radial distortion k3");
  v.Field("depth_scale", &depth_scale, "raw depth units per metre", Range::Positive());
  v.Field("readout_ms", &readout_ms, "rolling shutter: first-to-last row exposure delay, 0 = global shutter [ms]",
          Range::Closed(0.0, 1000.0));
  v.Field("timestamp_row", &timestamp_row, "rolling shutter: row the timestamp refers to (0 top, 0.5 middle, 1 bottom)",
          Range::Closed(0.0, 1.0));
}

namespace {

// Plausibility bounds: a calibration outside them is a mistake (a unit, a swapped or missing
// digit), not a camera. Every file in config/cameras and the synthetic scenes lie well inside.
constexpr double kMinFocalPerWidth = 0.1;   // fx / width: a field of view below ~157 degrees
constexpr double kMaxFocalPerWidth = 20.0;  // ... and above ~3 degrees
constexpr double kMaxAspect = 2.0;          // fy / fx within [1/2, 2]
constexpr double kMaxSkewPerFocal = 0.1;
constexpr double kMinDistortionFactor = 0.5;  // distorted / ideal radius over the image
constexpr double kMaxDistortionFactor = 1.5;
constexpr double kMaxTangential = 0.1;
constexpr double kMinDepthScale = 100.0;     // raw units per metre: centimetres ...
constexpr double kMaxDepthScale = 100000.0;  // ... to 10 micrometres
constexpr double kMaxReadoutMs = 200.0;      // below the frame period of a 5 Hz camera

std::string Num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

void CameraOptions::Validate() const {
  CameraOptions copy = *this;
  CheckRanges(VisitOf(&copy), "camera");
  if (cx < 0 || cx > width || cy < 0 || cy > height) {
    throw ConfigError("camera: principal point (cx, cy) = (" + Num(cx) + ", " + Num(cy) + ") lies outside the " +
                      std::to_string(width) + "x" + std::to_string(height) + " image");
  }
  const auto Implausible = [&](const std::string& what) {
    throw ConfigError("camera: " + what + " (an implausible calibration: check its units and digits)");
  };
  for (const auto& [key, f] : {std::pair<const char*, double>{"fx", fx}, {"fy", fy}}) {
    if (f < kMinFocalPerWidth * width || f > kMaxFocalPerWidth * width) {
      Implausible(std::string(key) + " = " + Num(f) + " px is not within [" + Num(kMinFocalPerWidth) + ", " +
                  Num(kMaxFocalPerWidth) + "] x the image width " + std::to_string(width) + " px");
    }
  }
  if (fy > kMaxAspect * fx || fx > kMaxAspect * fy) {
    Implausible("fx = " + Num(fx) + " and fy = " + Num(fy) + " px differ by more than a factor " + Num(kMaxAspect));
  }
  if (std::abs(skew) > kMaxSkewPerFocal * fx) {
    Implausible("skew = " + Num(skew) + " px exceeds " + Num(kMaxSkewPerFocal) + " x fx");
  }
  if (std::abs(p1) > kMaxTangential || std::abs(p2) > kMaxTangential) {
    Implausible("tangential distortion (p1, p2) = (" + Num(p1) + ", " + Num(p2) + ") beyond +-" + Num(kMaxTangential));
  }
  // Radial distortion over the image (normalised radius up to the farthest corner, with a margin):
  // a real lens keeps the distorted radius growing with the ideal one and within a factor of it.
  const double xr = std::max(cx, width - cx) / fx, yr = std::max(cy, height - cy) / fy;
  const double r_max = 1.2 * std::sqrt(xr * xr + yr * yr);
  double previous = 0.0;
  for (int i = 1; i <= 64; ++i) {
    const double r = r_max * i / 64.0, r2 = r * r;
    const double factor = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    if (factor < kMinDistortionFactor || factor > kMaxDistortionFactor || !(r * factor > previous)) {
      Implausible("the radial distortion (k1, k2, k3) = (" + Num(k1) + ", " + Num(k2) + ", " + Num(k3) +
                  ") scales a radius by " + Num(factor) + " inside the image (normalised radius " + Num(r) +
                  "); a real lens stays within [" + Num(kMinDistortionFactor) + ", " + Num(kMaxDistortionFactor) +
                  "] and keeps the image order");
    }
    previous = r * factor;
  }
  if (depth_scale < kMinDepthScale || depth_scale > kMaxDepthScale) {
    Implausible("depth_scale = " + Num(depth_scale) + " raw units per metre is not within [" + Num(kMinDepthScale) +
                ", " + Num(kMaxDepthScale) + "] (TUM 5000, RealSense 1000)");
  }
  if (readout_ms > kMaxReadoutMs) {
    Implausible("readout_ms = " + Num(readout_ms) + " exceeds " + Num(kMaxReadoutMs) +
                " ms: a rolling shutter's readout is shorter than the frame period");
  }
}

bool CameraOptions::operator==(const CameraOptions& o) const {
  return name == o.name && width == o.width && height == o.height && fx == o.fx && fy == o.fy && cx == o.cx &&
         cy == o.cy && skew == o.skew && k1 == o.k1 && k2 == o.k2 && p1 == o.p1 && p2 == o.p2 && k3 == o.k3 &&
         depth_scale == o.depth_scale && readout_ms == o.readout_ms && timestamp_row == o.timestamp_row;
}

PinholeCamera::PinholeCamera(const CameraOptions& options) : options_(options) {
  options_.Validate();
  has_distortion_ =
      options_.k1 != 0.0 || options_.k2 != 0.0 || options_.p1 != 0.0 || options_.p2 != 0.0 || options_.k3 != 0.0;
}

Vec2 PinholeCamera::DistortNormalized(const Vec2& xn) const {
  if (!has_distortion_) return xn;
  const auto& o = options_;
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (o.k1 + r2 * (o.k2 + r2 * o.k3));
  return {x * radial + 2.0 * o.p1 * x * y + o.p2 * (r2 + 2.0 * x * x),
          y * radial + o.p1 * (r2 + 2.0 * y * y) + 2.0 * o.p2 * x * y};
}

Vec2 PinholeCamera::UndistortNormalized(const Vec2& xd) const {
  if (!has_distortion_) return xd;
  // Gauss–Newton on distort(x) = xd, starting from xd; converges in a few steps for the
  // distortion of real RGB-D cameras.
  Vec2 x = xd;
  const auto& o = options_;
  for (int it = 0; it < 20; ++it) {
    const Vec2 r = DistortNormalized(x) - xd;
    if (r.squaredNorm() < 1e-24) break;
    const double u = x.x(), w = x.y();
    const double r2 = u * u + w * w;
    const double radial = 1.0 + r2 * (o.k1 + r2 * (o.k2 + r2 * o.k3));
    const double dradial = o.k1 + 2.0 * o.k2 * r2 + 3.0 * o.k3 * r2 * r2;  // d radial / d r2
    Eigen::Matrix2d J;
    J(0, 0) = radial + u * dradial * 2.0 * u + 2.0 * o.p1 * w + 6.0 * o.p2 * u;
    J(0, 1) = u * dradial * 2.0 * w + 2.0 * o.p1 * u + 2.0 * o.p2 * w;
    J(1, 0) = w * dradial * 2.0 * u + 2.0 * o.p1 * u + 2.0 * o.p2 * w;
    J(1, 1) = radial + w * dradial * 2.0 * w + 6.0 * o.p1 * w + 2.0 * o.p2 * u;
    x -= J.inverse() * r;
  }
  return x;
}

Vec2 PinholeCamera::ProjectUndistorted(const Vec3& p) const {
  const Vec2 xn(p.x() / p.z(), p.y() / p.z());
  return {options_.fx * xn.x() + options_.skew * xn.y() + options_.cx, options_.fy * xn.y() + options_.cy};
}

bool PinholeCamera::Project(const Vec3& p, Vec2* px) const {
  if (!(p.z() > 0.0)) return false;
  const Vec2 xd = DistortNormalized(Vec2(p.x() / p.z(), p.y() / p.z()));
  *px = {options_.fx * xd.x() + options_.skew * xd.y() + options_.cx, options_.fy * xd.y() + options_.cy};
  return true;
}

Vec2 PinholeCamera::Undistort(const Vec2& px) const {
  if (!has_distortion_) return px;
  const double yn = (px.y() - options_.cy) / options_.fy;
  const double xn = (px.x() - options_.cx - options_.skew * yn) / options_.fx;
  const Vec2 u = UndistortNormalized(Vec2(xn, yn));
  return {options_.fx * u.x() + options_.skew * u.y() + options_.cx, options_.fy * u.y() + options_.cy};
}

Vec2 PinholeCamera::Distort(const Vec2& px) const {
  if (!has_distortion_) return px;
  const double yn = (px.y() - options_.cy) / options_.fy;
  const double xn = (px.x() - options_.cx - options_.skew * yn) / options_.fx;
  const Vec2 d = DistortNormalized(Vec2(xn, yn));
  return {options_.fx * d.x() + options_.skew * d.y() + options_.cx, options_.fy * d.y() + options_.cy};
}

Vec3 PinholeCamera::BackProject(const Vec2& px, double depth_m) const {
  const double yd = (px.y() - options_.cy) / options_.fy;
  const double xd = (px.x() - options_.cx - options_.skew * yd) / options_.fx;
  const Vec2 xn = UndistortNormalized(Vec2(xd, yd));
  return {xn.x() * depth_m, xn.y() * depth_m, depth_m};
}

bool PinholeCamera::InImage(const Vec2& px, double border) const {
  return px.x() >= -0.5 + border && px.y() >= -0.5 + border && px.x() < options_.width - 0.5 - border &&
         px.y() < options_.height - 0.5 - border;
}

cv::Matx33d PinholeCamera::K() const {
  return {options_.fx, options_.skew, options_.cx, 0.0, options_.fy, options_.cy, 0.0, 0.0, 1.0};
}

Vec2 PinholeCamera::Normalise(const Vec2& px_distorted) const {
  const Vec2 u = Undistort(px_distorted);
  const double yn = (u.y() - options_.cy) / options_.fy;
  return Vec2((u.x() - options_.cx - options_.skew * yn) / options_.fx, yn);
}

cv::Mat PinholeCamera::DistCoeffs() const {
  return (cv::Mat_<double>(1, 5) << options_.k1, options_.k2, options_.p1, options_.p2, options_.k3);
}

}  // namespace mmvo
