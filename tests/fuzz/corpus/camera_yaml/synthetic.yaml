# The camera of MMVO's synthetic scenes (mmvo_synth): ideal pinhole, RealSense-like intrinsics.
camera:
  name: synthetic
  width: 640
  height: 480
  fx: 525.0
  fy: 525.0
  cx: 319.5
  cy: 239.5
  depth_scale: 5000
