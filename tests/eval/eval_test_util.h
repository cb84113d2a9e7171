// Small builders shared by the eval tests: poses from angle/translation, trajectories on a clock.
#pragma once

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "mmvo/core/pose.h"
#include "mmvo/io/trajectory_io.h"

namespace mmvo::test {

inline double Deg(double deg) { return deg * M_PI / 180.0; }

inline Mat3 RotZ(double deg) { return Eigen::AngleAxisd(Deg(deg), Vec3::UnitZ()).toRotationMatrix(); }
inline Mat3 RotX(double deg) { return Eigen::AngleAxisd(Deg(deg), Vec3::UnitX()).toRotationMatrix(); }

inline Isometry3 Se3(const Mat3& R, const Vec3& t) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

inline Isometry3 Trans(double x, double y, double z) { return Se3(Mat3::Identity(), Vec3(x, y, z)); }

// Poses T[k] stamped t0 + k * dt.
inline Trajectory OnClock(const std::vector<Isometry3>& T, double t0 = 100.0, double dt = 1.0 / 30.0) {
  Trajectory out;
  for (size_t k = 0; k < T.size(); ++k) out.push_back({t0 + k * dt, T[k]});
  return out;
}

inline std::vector<Vec3> Positions(const Trajectory& traj) {
  std::vector<Vec3> out;
  for (const auto& p : traj) out.push_back(p.T_world_cam.translation());
  return out;
}

// TUM text of `traj`; `markers` maps a pose index to an "# origin <id>" line written before it.
inline std::string TumText(const Trajectory& traj, const std::vector<std::pair<int, int>>& markers = {}) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  size_t m = 0;
  for (size_t k = 0; k < traj.size(); ++k) {
    for (; m < markers.size() && markers[m].first == static_cast<int>(k); ++m) {
      text += "# origin " + std::to_string(markers[m].second) + "\n";
    }
    text += FormatTumLine(traj[k]) + "\n";
  }
  return text;
}

}  // namespace mmvo::test
