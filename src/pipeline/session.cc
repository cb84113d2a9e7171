#include "mmvo/pipeline/session.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <vector>

#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/text_output.h"
#include "mmvo/imu/imu_options.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/io/dataset.h"
#include "mmvo/pipeline/camera_selection.h"

namespace mmvo {

namespace {

// A rolling shutter reads its rows out within one frame: a readout longer than the sequence's
// median frame period is a wrong unit or digit (CameraOptions::Validate bounds it absolutely).
void CheckReadout(const PinholeCamera& camera, const SequenceReader& reader, const std::string& source) {
  if (!camera.HasRollingShutter()) return;
  std::vector<double> t = reader.FrameTimestamps();
  if (t.size() < 3) return;
  std::vector<double> dt;
  for (size_t i = 1; i < t.size(); ++i) dt.push_back(t[i] - t[i - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<long>(dt.size() / 2), dt.end());
  const double period_ms = dt[dt.size() / 2] * 1000.0;
  if (camera.options().readout_ms > period_ms) {
    throw ConfigError(
        StrPrintf("%s: camera.readout_ms = %g ms is longer than the frame period of %s (%.1f ms, the "
                  "median): a rolling shutter reads its rows out within a frame",
                  source.c_str(), camera.options().readout_ms, reader.Name().c_str(), period_ms));
  }
}

}  // namespace

TrackingSession OpenTrackingSession(const std::string& sequence_dir, const std::string& config_name_or_path,
                                    const std::string& camera_flag, const std::vector<std::string>& overrides,
                                    const SequenceOpener& opener) {
  auto log = Logger("pipeline");
  TrackingSession s;
  s.config_file = FindConfigFile(config_name_or_path);
  s.config = LoadPipelineConfig(s.config_file);
  ApplyConfigOverrides(overrides, &s.config);
  if (!overrides.empty()) log->info("{} override(s) from --set", overrides.size());
  log->info("configuration '{}' ({}):\n{}", s.config.name, s.config_file, DumpPipelineConfig(s.config));
  std::unique_ptr<SequenceReader> recording;
  CameraOptions embedded;
  if (opener) {
    recording = opener(s.config.dataset);
    if (camera_flag.empty() && recording->CalibrationFile().empty()) {
      if (!recording->EmbeddedCamera(&embedded)) {
        throw ConfigError("'" + sequence_dir +
                          "' carries no calibration (no camera info): pass --camera FILE or a name " +
                          "(tum_fr1, tum_fr2, tum_fr3, indoormcd_front)");
      }
      s.camera = PinholeCamera(embedded);
      s.camera_file = "";
      CheckReadout(s.camera, *recording, sequence_dir + " (its camera_info)");
      log->info("camera '{}' from the recording {} ({}x{}, fx {:.2f}, fy {:.2f}, cx {:.2f}, cy {:.2f})", embedded.name,
                sequence_dir, embedded.width, embedded.height, embedded.fx, embedded.fy, embedded.cx, embedded.cy);
      s.reader = std::move(recording);
      return s;
    }
    s.camera_file = ResolveCameraFile(sequence_dir, camera_flag, recording.get());
  } else {
    // The reader is opened once to find a calibration shipped with the sequence (index files only,
    // no images), then again with the camera's depth scale.
    const auto probe = OpenSequence(sequence_dir, s.config.dataset, 1.0);
    s.camera_file = ResolveCameraFile(sequence_dir, camera_flag, probe.get());
  }
  s.camera = LoadCamera(s.camera_file);
  log->info("camera '{}' from {}", s.camera.options().name, s.camera_file);
  CameraImuOptions rig;
  if (LoadCameraImu(s.camera_file, &rig)) {
    // The rig's IMU extrinsics and clock offset; --set still has the last word.
    s.config.tracker.imu.T_cam_imu = rig.T_cam_imu;
    s.config.tracker.imu.time_offset_s = rig.time_offset_s;
    ApplyConfigOverrides(overrides, &s.config);
    s.config.Validate();
    log->info("IMU extrinsics and time offset ({} s) from {}", s.config.tracker.imu.time_offset_s, s.camera_file);
  }
  // A recording of its own kind knows its depth units; a folder's come from the camera.
  s.reader = recording ? std::move(recording) : OpenSequence(sequence_dir, s.config.dataset, s.camera.depth_scale());
  CheckReadout(s.camera, *s.reader, s.camera_file);
  return s;
}

}  // namespace mmvo
