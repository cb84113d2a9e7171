# OpenCV rgbd odometry as the peer baseline (issue 5).
list(APPEND MMVO_SOURCES
  src/baseline/rgbd_odometry.cc)
