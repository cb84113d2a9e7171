// Analytic camera trajectories through the synthetic room (world frame: see synth/scene.h; z up,
// gravity along -z). Position and orientation are sums of sines, so velocity, acceleration and
// angular velocity are exact derivatives and the simulated IMU matches the ground truth exactly.
//
//   handheld: 6-DoF walk around the middle of the room at 1.2-1.6 m height, looking inwards and
//             slightly down, with yaw/pitch/roll sway and a small walking bob; ~0.45 m/s mean
//             speed, up to ~50°/s rotation at speed_scale 1.
//   planar:   a wheeled base: x, y and yaw only, camera at 0.4 m, optical axis horizontal and along
//             the direction of travel; ~0.35 m/s.
// Both keep the camera at least 1 m from the walls and clear of the furniture, at any time.
//
// Rotation bursts (stress scenes for IMU-aided tracking): every `period_s` seconds of sequence time
// the camera turns about the world vertical by `peak_deg_s * duration_s / 2` degrees within
// `duration_s`, with the smooth rate profile peak * (1 - cos(2 pi u)) / 2, u in [0, 1]; bursts
// alternate left and right so the view returns. Position is unchanged, so the camera stays clear of
// walls and furniture.
#pragma once

#include <string>

#include "mmvo/core/options.h"
#include "mmvo/core/pose.h"

namespace mmvo {

struct RotationBurstOptions {
  double period_s = 0.0;      // time between burst starts [s]; 0 = no bursts
  double first_s = 2.0;       // sequence time of the first burst's start [s]
  double duration_s = 0.4;    // length of one burst [s]
  double peak_deg_s = 360.0;  // peak yaw rate within a burst [deg/s]

  void Visit(OptionVisitor& v);
};

struct TrajectoryOptions {
  std::string type = "handheld";  // handheld | planar
  double speed_scale = 1.0;       // time runs this much faster along the path
  double time_offset_s = 0.0;     // path time at the first frame [s], to start elsewhere on it
  RotationBurstOptions rotation_bursts;

  void Visit(OptionVisitor& v);
  void Validate() const;
};

// Motion of the camera at one instant.
struct TrajectoryState {
  Isometry3 T_world_cam = Isometry3::Identity();
  Vec3 velocity_world_m_s = Vec3::Zero();
  Vec3 acceleration_world_m_s2 = Vec3::Zero();
  Vec3 angular_velocity_cam_rad_s = Vec3::Zero();  // body rate expressed in the camera frame
};

class SyntheticTrajectory {
 public:
  // `start_time_s`: the timestamp at which the path time is `options.time_offset_s`.
  SyntheticTrajectory(const TrajectoryOptions& options, double start_time_s);

  TrajectoryState State(double t_s) const;
  Isometry3 Pose(double t_s) const { return State(t_s).T_world_cam; }
  const TrajectoryOptions& options() const { return options_; }

 private:
  TrajectoryOptions options_;
  double start_time_s_;
  bool planar_;
};

}  // namespace mmvo
