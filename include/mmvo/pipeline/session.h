// Everything a tool needs to track a recorded sequence: the configuration, the camera and the
// reader, resolved and validated in one place (mmvo_replay and mmvo_bench use it).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/io/sequence.h"
#include "mmvo/pipeline/pipeline_config.h"

namespace mmvo {

struct TrackingSession {
  PipelineConfig config;
  std::string config_file;
  PinholeCamera camera;
  std::string camera_file;
  std::unique_ptr<SequenceReader> reader;
};

// Opens a sequence that is not a folder (a rosbag through the ROS adapter) with the configuration's
// dataset options. Such a recording carries its own depth units and, usually, its calibration
// (SequenceReader::EmbeddedCamera).
using SequenceOpener = std::function<std::unique_ptr<SequenceReader>(const DatasetOptions& dataset)>;

// Loads the configuration (name or file), applies `overrides` (ApplyConfigOverrides), finds the
// camera (see ResolveCameraFile), opens the sequence with the camera's depth scale and logs the
// effective configuration. With `opener`, the sequence comes from it instead of the folder
// `sequence_dir` (then only a name for messages), and the camera is `camera_flag`, else the
// recording's calibration file, else its embedded calibration. Throws Error.
TrackingSession OpenTrackingSession(const std::string& sequence_dir, const std::string& config_name_or_path,
                                    const std::string& camera_flag, const std::vector<std::string>& overrides = {},
                                    const SequenceOpener& opener = {});

}  // namespace mmvo
