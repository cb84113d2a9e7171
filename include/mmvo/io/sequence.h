// Streaming access to a recorded RGB-D(-IMU) sequence. Index files are read when the reader is
// opened; images are read one frame at a time by Next(), so a sequence never sits in memory whole.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/core/pose.h"

namespace mmvo {

// Outcome of reading one frame.
enum class ReadStatus {
  kOk,       // `frame` holds the next frame
  kCorrupt,  // this frame could not be read; `error` says why; the reader has moved past it
  kEnd,      // no more frames
};

struct ReadResult {
  ReadStatus status = ReadStatus::kEnd;
  std::string error;  // for kCorrupt: message naming the file (and line)
};

class SequenceReader {
 public:
  virtual ~SequenceReader() = default;

  // Human-readable name (usually the folder name).
  virtual std::string Name() const = 0;
  // Number of associated frames that Next() will visit (corrupt ones included).
  virtual int NumFrames() const = 0;
  // Reads the next frame into *frame. Never throws for a bad image: it reports kCorrupt.
  virtual ReadResult Next(RgbdFrame* frame) = 0;
  // Ground truth (camera-to-world) if the sequence has it, otherwise empty.
  virtual const Trajectory& GroundTruth() const = 0;
  // IMU samples if the sequence has them (sorted by time), otherwise empty.
  virtual const ImuSamples& Imu() const = 0;
  // Timestamps of all associated frames, in order.
  virtual std::vector<double> FrameTimestamps() const = 0;
  // Path of a calibration file (camera YAML, top-level key `camera`) that ships with the sequence,
  // or empty when the sequence has none (the caller then needs a camera from elsewhere).
  virtual std::string CalibrationFile() const { return ""; }
  // A calibration carried inside the recording itself (a rosbag's camera_info): true and *camera
  // set when there is one. A calibration file (CalibrationFile, --camera) takes precedence.
  virtual bool EmbeddedCamera(CameraOptions* camera) const { return false; }
  // Every file the reader reads (index lists, images, ground truth, IMU files, calibration, the
  // recording itself), so that a tool can refuse an output path that would overwrite one.
  virtual std::vector<std::string> InputFiles() const { return {}; }
};

}  // namespace mmvo
