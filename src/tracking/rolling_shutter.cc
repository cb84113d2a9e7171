#include "tracking/rolling_shutter.h"

#include <algorithm>
#include <cmath>

#include "tracking/keyframe.h"

namespace mmvo {

namespace {

// Where the camera at the frame's timestamp sees what the row at `px` saw; false when the moved
// point leaves the front of the camera.
bool ToTimestamp(const PinholeCamera& camera, const CameraRates& rates, const Vec2& px, double depth_m, Vec2* moved) {
  const double dt = camera.RowTimeOffset(px.y());
  const Mat3 R = ExpSO3(dt * rates.angular_rad_s);
  Vec3 p;
  if (depth_m > 0.0) {
    p = R * camera.BackProject(px, depth_m) + dt * rates.linear_m_s;
  } else {
    p = R * camera.BackProject(px, 1.0);  // a direction: the rotation alone
  }
  return camera.Project(p, moved);
}

}  // namespace

RollingShutterReport CompensateRollingShutter(const PinholeCamera& camera, const CameraRates& rates,
                                              const RgbdFrame& frame, const DepthOptions& depth,
                                              FrameFeatures* features) {
  RollingShutterReport report;
  if (!camera.HasRollingShutter() || (rates.angular_rad_s.isZero(0.0) && rates.linear_m_s.isZero(0.0))) {
    return report;
  }
  double sum = 0.0;
  auto record = [&](const Vec2& from, const Vec2& to) {
    const double d = (to - from).norm();
    sum += d;
    report.max_shift_px = std::max(report.max_shift_px, d);
    ++report.moved;
  };
  for (PointFeatures& set : features->points) {
    for (cv::KeyPoint& k : set.keypoints) {
      const Vec2 px(k.pt.x, k.pt.y);
      Vec2 moved;
      if (!ToTimestamp(camera, rates, px, ReliableDepthAt(frame, k.pt, depth), &moved)) continue;
      record(px, moved);
      k.pt = cv::Point2f(static_cast<float>(moved.x()), static_cast<float>(moved.y()));
    }
  }
  for (LineFeatures& set : features->lines) {
    for (cv::line_descriptor::KeyLine& kl : set.keylines) {
      const Vec2 a(kl.startPointX, kl.startPointY), b(kl.endPointX, kl.endPointY);
      Vec2 a2, b2;
      if (!ToTimestamp(camera, rates, a, 0.0, &a2) || !ToTimestamp(camera, rates, b, 0.0, &b2)) continue;
      record(a, a2);
      record(b, b2);
      kl.startPointX = kl.sPointInOctaveX = static_cast<float>(a2.x());
      kl.startPointY = kl.sPointInOctaveY = static_cast<float>(a2.y());
      kl.endPointX = kl.ePointInOctaveX = static_cast<float>(b2.x());
      kl.endPointY = kl.ePointInOctaveY = static_cast<float>(b2.y());
      kl.pt = cv::Point2f(static_cast<float>(0.5 * (a2.x() + b2.x())), static_cast<float>(0.5 * (a2.y() + b2.y())));
      kl.lineLength = static_cast<float>((b2 - a2).norm());
      kl.angle = static_cast<float>(std::atan2(b2.y() - a2.y(), b2.x() - a2.x()));
    }
  }
  if (report.moved > 0) report.mean_shift_px = sum / report.moved;
  return report;
}

}  // namespace mmvo
