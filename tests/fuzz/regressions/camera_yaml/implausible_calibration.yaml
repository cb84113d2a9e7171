camera:
  width: 640
  height: 480
  fx: 1e-30
  fy: 1e-30
  cx: 319.5
  cy: 239.5
  k1: 1e6
  depth_scale: 1e-9
  readout_ms: 999
