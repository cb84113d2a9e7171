// Everything a tool needs to track a recorded sequence: the configuration, the camera and the
// reader, resolved and validated in one place (mmvo_replay and mmvo_bench use it).
#pragma once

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

// Loads the configuration (name or file), applies `overrides` (ApplyConfigOverrides), finds the
// camera (see ResolveCameraFile), opens the sequence with the camera's depth scale and logs the
// effective configuration. Throws Error.
TrackingSession OpenTrackingSession(const std::string& sequence_dir, const std::string& config_name_or_path,
                                    const std::string& camera_flag,
                                    const std::vector<std::string>& overrides = {});

}  // namespace mmvo
