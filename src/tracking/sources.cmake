list(APPEND MMVO_SOURCES
  src/tracking/budget_controller.cc
  src/tracking/budget_feedback.cc
  src/tracking/frame_extraction.cc
  src/tracking/frame_processor.cc
  src/tracking/imu_prior.cc
  src/tracking/keyframe.cc
  src/tracking/keyframe_history.cc
  src/tracking/keyframe_selector.cc
  src/tracking/keyframe_tracking.cc
  src/tracking/map_stage.cc
  src/tracking/motion_model.cc
  src/tracking/relocalisation.cc
  src/tracking/rolling_shutter.cc
  src/tracking/scoring.cc
  src/tracking/tracker.cc
  src/tracking/tracker_options.cc
  src/tracking/tracker_state.cc)
