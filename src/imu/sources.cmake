list(APPEND MMVO_SOURCES
  src/imu/imu_consistency.cc
  src/imu/imu_options.cc
  src/imu/imu_stream.cc
  src/imu/inertial_estimator.cc
  src/imu/preintegration.cc)
