list(APPEND MMVO_SOURCES
  src/io/camera_file.cc
  src/io/text_lines.cc
  src/io/trajectory_io.cc
  src/io/dataset.cc
  src/io/image_file.cc
  src/io/imu_io.cc
  src/io/indexed_sequence.cc
  src/io/indoormcd_dataset.cc
  src/io/tum_dataset.cc)
