#include "mmvo/synth/trajectory.h"

#include <cmath>
#include <initializer_list>
#include <vector>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {
namespace {

// A value and its first two derivatives with respect to path time.
struct Jet {
  double f = 0.0, d1 = 0.0, d2 = 0.0;
};

struct SineTerm {
  double amplitude, frequency_rad_s, phase_rad;
};

// f(tau) = offset + rate * tau + sum of a * sin(w * tau + phi).
Jet SineSum(double tau, double offset, double rate, std::initializer_list<SineTerm> terms) {
  Jet j{offset + rate * tau, rate, 0.0};
  for (const SineTerm& s : terms) {
    const double arg = s.frequency_rad_s * tau + s.phase_rad;
    j.f += s.amplitude * std::sin(arg);
    j.d1 += s.amplitude * s.frequency_rad_s * std::cos(arg);
    j.d2 -= s.amplitude * s.frequency_rad_s * s.frequency_rad_s * std::sin(arg);
  }
  return j;
}

// Point on a wobbling ellipse: centre + (a r cos(alpha), b r sin(alpha)), with derivatives.
void Ellipse(const Jet& alpha, const Jet& r, double cx, double cy, double a, double b, Jet* x, Jet* y) {
  const double c = std::cos(alpha.f), s = std::sin(alpha.f);
  const double w = alpha.d1;
  x->f = cx + a * r.f * c;
  x->d1 = a * (r.d1 * c - r.f * s * w);
  x->d2 = a * (r.d2 * c - 2.0 * r.d1 * s * w - r.f * c * w * w - r.f * s * alpha.d2);
  y->f = cy + b * r.f * s;
  y->d1 = b * (r.d1 * s + r.f * c * w);
  y->d2 = b * (r.d2 * s + 2.0 * r.d1 * c * w - r.f * s * w * w + r.f * c * alpha.d2);
}

// Camera axes in the body frame (x forward, y left, z up): camera x = right = -y, camera y = down
// = -z, camera z = forward = x.
Mat3 BodyToCamera() {
  Mat3 M;
  M << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return M;
}

// Yaw added by the rotation bursts at sequence time `t` [s] since the first frame, with derivatives
// in sequence time.
Jet BurstYaw(const RotationBurstOptions& o, double t) {
  Jet j;
  if (o.period_s <= 0.0 || t < o.first_s) return j;
  const double since = t - o.first_s;
  const auto n = static_cast<long>(std::floor(since / o.period_s));
  const double amplitude = DegToRad(o.peak_deg_s) * o.duration_s / 2.0;
  // Completed bursts alternate +A, -A: after an odd number the view is turned by +A.
  const double sign = (n % 2 == 0) ? 1.0 : -1.0;
  j.f = (n % 2 == 0) ? 0.0 : amplitude;
  const double u = (since - n * o.period_s) / o.duration_s;
  if (u >= 1.0) {
    j.f += sign * amplitude;
    return j;
  }
  const double w = 2.0 * kPi;
  j.f += sign * amplitude * (u - std::sin(w * u) / w);
  j.d1 = sign * amplitude / o.duration_s * (1.0 - std::cos(w * u));
  j.d2 = sign * amplitude / (o.duration_s * o.duration_s) * w * std::sin(w * u);
  return j;
}

}  // namespace

void RotationBurstOptions::Visit(OptionVisitor& v) {
  v.Field("period_s", &period_s, "time between rotation bursts [s], 0 = none", Range::NonNegative());
  v.Field("first_s", &first_s, "start of the first burst after the first frame [s]", Range::NonNegative());
  v.Field("duration_s", &duration_s, "length of one burst [s]", Range::Closed(0.05, 5.0));
  v.Field("peak_deg_s", &peak_deg_s, "peak yaw rate in a burst [deg/s]", Range::Closed(0.0, 2000.0));
}

void TrajectoryOptions::Visit(OptionVisitor& v) {
  v.Field("type", &type, "trajectory shape", {"handheld", "planar"});
  v.Field("speed_scale", &speed_scale, "speed multiplier along the path", Range::Closed(0.01, 10.0));
  v.Field("time_offset_s", &time_offset_s, "path time at the first frame [s]", Range::NonNegative());
  v.Nested("rotation_bursts", &rotation_bursts);
}

void TrajectoryOptions::Validate() const {
  TrajectoryOptions copy = *this;
  CheckRanges(VisitOf(&copy), "trajectory");
  const RotationBurstOptions& b = rotation_bursts;
  if (b.period_s > 0.0 && b.period_s < b.duration_s) {
    throw ConfigError("trajectory.rotation_bursts.period_s: " + std::to_string(b.period_s) +
                      " s is shorter than duration_s (" + std::to_string(b.duration_s) +
                      " s); bursts must not overlap");
  }
}

SyntheticTrajectory::SyntheticTrajectory(const TrajectoryOptions& options, double start_time_s)
    : options_(options), start_time_s_(start_time_s), planar_(options.type == "planar") {
  options_.Validate();
}

TrajectoryState SyntheticTrajectory::State(double t_s) const {
  const double k = options_.speed_scale;
  const double tau = options_.time_offset_s + k * (t_s - start_time_s_);
  Jet x, y, z, yaw, pitch, roll;  // pitch > 0 looks down
  if (planar_) {
    const Jet alpha = SineSum(tau, 0.0, 0.3, {{0.2, 0.23, 0.5}});
    const Jet r = SineSum(tau, 1.0, 0.0, {{0.1, 0.41, 0.9}});
    Ellipse(alpha, r, 3.0, 2.35, 1.4, 0.9, &x, &y);
    z.f = 0.4;
    // A wheeled base drives where it points: yaw is the heading of the velocity.
    const double speed2 = x.d1 * x.d1 + y.d1 * y.d1;
    yaw.f = std::atan2(y.d1, x.d1);
    yaw.d1 = (x.d1 * y.d2 - y.d1 * x.d2) / speed2;
  } else {
    const Jet alpha = SineSum(tau, 0.3, 0.35, {{0.25, 0.21, 0.4}, {0.05, 0.67, 2.1}});
    const Jet r = SineSum(tau, 1.0, 0.0, {{0.12, 0.37, 1.1}, {0.05, 0.83, 0.2}});
    Ellipse(alpha, r, 3.0, 2.35, 1.45, 0.95, &x, &y);
    z = SineSum(tau, 1.4, 0.0, {{0.12, 0.5, 0.3}, {0.04, 1.7, 0.0}, {0.006, 9.0, 0.5}});
    // Looking roughly at the room's centre (yaw = alpha + pi) and swaying around that.
    const Jet sway = SineSum(tau, 0.0, 0.0, {{0.45, 0.35, 0.7}, {0.2, 1.2, 2.5}});
    yaw = {alpha.f + kPi + sway.f, alpha.d1 + sway.d1, alpha.d2 + sway.d2};
    pitch = SineSum(tau, 0.25, 0.0, {{0.12, 0.43, 0.2}, {0.05, 1.3, 1.0}});
    roll = SineSum(tau, 0.0, 0.0, {{0.06, 0.51, 2.0}, {0.03, 1.9, 0.4}});
  }
  if (options_.rotation_bursts.period_s > 0.0) {
    // Bursts run in sequence time, not path time: convert their derivatives to path time.
    const Jet b = BurstYaw(options_.rotation_bursts, t_s - start_time_s_);
    yaw.f += b.f;
    yaw.d1 += b.d1 / k;
    yaw.d2 += b.d2 / (k * k);
  }
  const Mat3 Rz = Eigen::AngleAxisd(yaw.f, Vec3::UnitZ()).toRotationMatrix();
  const Mat3 Ry = Eigen::AngleAxisd(pitch.f, Vec3::UnitY()).toRotationMatrix();
  const Mat3 Rx = Eigen::AngleAxisd(roll.f, Vec3::UnitX()).toRotationMatrix();
  const Mat3 R_world_cam = Rz * Ry * Rx * BodyToCamera();
  // Z-Y-X Euler rates to the world-frame angular velocity.
  const Vec3 omega_world =
      yaw.d1 * Vec3::UnitZ() + pitch.d1 * (Rz * Vec3::UnitY()) + roll.d1 * (Rz * Ry * Vec3::UnitX());

  TrajectoryState s;
  s.T_world_cam.linear() = R_world_cam;
  s.T_world_cam.translation() = Vec3(x.f, y.f, z.f);
  s.velocity_world_m_s = k * Vec3(x.d1, y.d1, z.d1);
  s.acceleration_world_m_s2 = k * k * Vec3(x.d2, y.d2, z.d2);
  s.angular_velocity_cam_rad_s = k * (R_world_cam.transpose() * omega_world);
  return s;
}

}  // namespace mmvo
