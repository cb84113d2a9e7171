# TUM RGB-D Freiburg 1 (Kinect), from the benchmark's documentation.
camera:
  name: tum_freiburg1
  width: 640
  height: 480
  fx: 517.3
  fy: 516.5
  cx: 318.6
  cy: 255.3
  k1: 0.2624
  k2: -0.9531
  p1: -0.0054
  p2: 0.0026
  k3: 1.1633
  depth_scale: 5000
