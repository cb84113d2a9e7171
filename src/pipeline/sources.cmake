list(APPEND MMVO_SOURCES
  src/pipeline/benchmark.cc
  src/pipeline/camera_selection.cc
  src/pipeline/depth_check.cc
  src/pipeline/frame_loop.cc
  src/pipeline/frame_pipeline.cc
  src/pipeline/imu_feed.cc
  src/pipeline/live.cc
  src/pipeline/pipeline_config.cc
  src/pipeline/progress.cc
  src/pipeline/replay.cc
  src/pipeline/replay_outputs.cc
  src/pipeline/session.cc)
set_source_files_properties(src/pipeline/pipeline_config.cc PROPERTIES
  COMPILE_DEFINITIONS "MMVO_SOURCE_CONFIG_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/config\"")
