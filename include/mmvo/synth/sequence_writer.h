// Writes a synthetic sequence to disk in the layouts MMVO's readers read.
//
// TUM RGB-D ("tum"), into `dir`:
//   rgb/<t>.png, depth/<t>.png  colour (8-bit BGR) and depth (16-bit, 5000 units per metre, 0 =
//   none);
//                               <t> is the stamp in seconds with 6 decimals, e.g. 1000.033333
//   rgb.txt, depth.txt          `timestamp filename` (e.g. `1000.033333 rgb/1000.033333.png`) after
//                               three '#' lines; depth stamps are the colour stamps plus
//                               tum_depth_offset_s (depth is rendered at the colour pose)
//   groundtruth.txt             three '#' lines, then `timestamp tx ty tz qx qy qz qw` (camera-to-
//                               world) at groundtruth_rate_hz, like TUM's motion capture
//   accelerometer.txt           three '#' lines, then `timestamp ax ay az` [m/s^2]
//   imu.txt                     `# timestamp gx gy gz ax ay az`, then one sample per line
//   camera.yaml                 our camera format (top-level `camera:`), depth_scale 5000
// IndoorMCD ("indoormcd"), `dir` being the sequence folder:
//   front/rgb/<ns>.png, front/depth/<ns>.png  <ns> = stamp in integer nanoseconds; depth 16-bit,
//                               1000 units per metre (RealSense millimetres); same stamp for both
//   gt.txt                      two header lines, then `timestamp tx ty tz qx qy qz qw` (seconds)
//   imu.txt                     `# timestamp_s gx gy gz ax ay az`, then one sample per line
//   front/camera.yaml           our camera format, depth_scale 1000
// IMU files are written only when the sequence has IMU samples (gyro rad/s, accel m/s^2, camera
// frame; see synth/imu_sim.h). Both layouts also get synthetic.yaml, the effective options
// (top-level `synthetic:`), so that a run can be repeated. Depth of another scale is converted
// (rounded).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mmvo/synth/synthetic_options.h"
#include "mmvo/synth/synthetic_sequence.h"

namespace mmvo {

struct SequenceWriteOptions {
  double groundtruth_rate_hz = 100.0;  // ground-truth pose rate [Hz]; 0 = one pose per frame
  double tum_depth_offset_s = -0.004;  // TUM layout: depth stamp minus colour stamp [s]
  int png_compression = 1;             // zlib level 0-9 (1 is fast and nearly as small)
};

// Called after each written frame.
using WriteProgress = std::function<void(int frames_done, int frames_total)>;

// Names accepted by WriteSequence: "tum", "indoormcd".
std::vector<std::string> SequenceLayouts();

// Layout defaults applied to options before the user's settings: IndoorMCD records at 15 Hz with
// millimetre depth; TUM keeps 30 Hz and 5000 units per metre. Throws ConfigError for an unknown
// layout.
void ApplyLayoutDefaults(const std::string& layout, SyntheticOptions* options);

// Whether `dir` can take a sequence: missing, an empty folder, or (with `force`) any folder. Throws
// InvalidInput naming it otherwise ("'DIR' is not empty (use --force to write into it)").
void CheckSequenceFolder(const std::string& dir, bool force);

// Renders every frame of `sequence` and writes it with its ground truth and IMU. Throws IoError
// naming the file that could not be written, ConfigError for an unknown layout.
void WriteSequence(const std::string& layout, SyntheticSequence& sequence, const std::string& dir,
                   const SequenceWriteOptions& options = {}, const WriteProgress& progress = {});
// The ground truth the writers store: poses on a grid of `rate_hz` covering the frames (plus 50 ms
// either side), or the frame poses when the rate is 0.
Trajectory GroundTruthPoses(const SyntheticSequence& sequence, double rate_hz);

// The IMU samples as a written imu.txt holds them (stamps to the microsecond, values to 9 decimals),
// for writers of other formats that must carry the same samples as the folder layouts.
ImuSamples ImuAsWritten(const ImuSamples& imu);

// One output layout as a whole, for tools that write any of them: its defaults (applied before
// the user's settings), the check of the destination (InvalidInput naming it) and the writer.
// FolderLayout gives "tum" and "indoormcd" (ConfigError for another name); the ROS adapter adds
// the rosbag (mmvo_ros::RosbagLayout).
struct SequenceLayout {
  std::function<void(SyntheticOptions*)> apply_defaults;
  std::function<void(const std::string& destination, bool force)> check_destination;
  std::function<void(SyntheticSequence&, const std::string& destination, const WriteProgress&)> write;
};
SequenceLayout FolderLayout(const std::string& name);

void WriteTumRgbd(SyntheticSequence& sequence, const std::string& dir, const SequenceWriteOptions& options = {},
                  const WriteProgress& progress = {});
void WriteIndoorMcd(SyntheticSequence& sequence, const std::string& dir, const SequenceWriteOptions& options = {},
                    const WriteProgress& progress = {});

}  // namespace mmvo
