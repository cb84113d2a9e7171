list(APPEND MMVO_SOURCES
  src/core/camera.cc
  src/core/frame.cc
  src/core/job_pool.cc
  src/core/file_paths.cc
  src/core/text_output.cc
  src/core/thread_priority.cc
  src/core/logging.cc
  src/core/options.cc
  src/core/pose.cc
  src/core/timing.cc)
