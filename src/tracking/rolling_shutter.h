// Internal: rolling-shutter compensation of a frame's feature observations.
//
// A rolling-shutter camera exposes its rows one after another (CameraOptions::readout_ms), so a
// feature in row v was seen from the camera's pose at t + dt(v), not at the frame's timestamp t.
// With the camera's velocity at t, known from the motion prior, each observation is moved to the
// pixel a global-shutter camera at t would have recorded: the point seen at t + dt, in that
// camera's frame p, is T_t_(t+dt) * p in the camera at t, with T_t_(t+dt) = exp(dt * (v, w)) to
// first order. Points with depth move exactly under this model; points without depth, and line
// endpoints, move by the rotation alone (the translation's share needs the depth). Everything
// after extraction (matching geometry, PnP, CME, the local map, bundle adjustment) then treats the
// frame as if it had a global shutter; descriptors stay as extracted, at the recorded pixels.
#pragma once

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/core/pose.h"
#include "mmvo/features/types.h"
#include "mmvo/tracking/tracker_options.h"

namespace mmvo {

// The camera's motion at a frame's timestamp, in its own frame.
struct CameraRates {
  Vec3 angular_rad_s = Vec3::Zero();
  Vec3 linear_m_s = Vec3::Zero();
};

struct RollingShutterReport {
  int moved = 0;               // observations moved (keypoints and line endpoints)
  double mean_shift_px = 0.0;  // their mean displacement [px]
  double max_shift_px = 0.0;
};

// Moves the keypoints and keyline endpoints of `features` (extracted from `frame`) to the frame's
// timestamp. Depth for the translation comes from the frame, as the tracker reads it
// (ReliableDepthAt with `depth`). A global-shutter camera or zero rates leave everything as it is.
RollingShutterReport CompensateRollingShutter(const PinholeCamera& camera, const CameraRates& rates,
                                              const RgbdFrame& frame, const DepthOptions& depth,
                                              FrameFeatures* features);

}  // namespace mmvo
