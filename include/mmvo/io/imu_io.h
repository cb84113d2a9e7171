// IMU text files: whitespace- or comma-separated, '#' comment lines, optional header lines;
// timestamps must increase strictly.
//   imu.txt (MMVO synthetic, IndoorMCD default):  timestamp_s gx gy gz ax ay az  [rad/s, m/s^2]
//   accelerometer.txt (TUM RGB-D Kinect):         timestamp_s ax ay az           [m/s^2]
// Other recordings (e.g. a RealSense driver's separate gyro and accelerometer streams at 250 and
// 400 Hz, nanosecond stamps, deg/s or g) are described by ImuFileFormat, the `dataset.imu:` section.
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/frame.h"
#include "mmvo/core/options.h"

namespace mmvo {

struct ImuFileFormat {
  // Column names per file: t (timestamp), gx gy gz (gyro), ax ay az (accelerometer), skip (ignored).
  // Each needed name appears exactly once; every line has exactly as many fields as names.
  std::vector<std::string> columns = {"t", "gx", "gy", "gz", "ax", "ay", "az"};  // combined file
  std::vector<std::string> gyro_columns = {"t", "gx", "gy", "gz"};               // separate gyro file
  std::vector<std::string> accel_columns = {"t", "ax", "ay", "az"};              // separate accelerometer file
  std::string timestamp_unit = "s";  // s | ms | us | ns (integer stamps are converted exactly)
  std::string gyro_unit = "rad_s";   // rad_s | deg_s
  std::string accel_unit = "m_s2";   // m_s2 | g (9.80665 m/s^2)
  int header_lines = 0;              // lines skipped at the top of each IMU file
  // Separate streams, relative to the sequence folder (both or neither). When given they replace
  // the combined file: accelerometer readings are interpolated linearly to the gyro stamps.
  std::string gyro_file;
  std::string accel_file;

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming dataset.imu.<key>
};

// Samples with gyro and accelerometer. Throws IoError naming the file and line for a missing file,
// a short line, a non-numeric or non-finite field or a timestamp that does not increase.
ImuSamples ReadImuFile(const std::string& path, const ImuFileFormat& format = {});

// Accelerometer-only samples (has_gyro = false), TUM's accelerometer.txt. Same errors.
ImuSamples ReadAccelerometerFile(const std::string& path);

// Separate gyro and accelerometer files merged at the gyro stamps, the accelerometer linearly
// interpolated between its two neighbouring samples when they are at most `max_accel_gap_s` apart;
// gyro samples outside the accelerometer's coverage or across a longer accelerometer gap are left
// out (`dropped`, if given, counts them), so the tracker sees a gap there. Same errors as
// ReadImuFile, for either file.
ImuSamples ReadSeparateImuFiles(const std::string& gyro_path, const std::string& accel_path,
                                const ImuFileFormat& format, double max_accel_gap_s = 0.1, int* dropped = nullptr);

// The merge ReadSeparateImuFiles does, for streams already in memory (gyro-only and
// accelerometer-only samples, each sorted by time).
ImuSamples MergeImuStreams(const ImuSamples& gyro, const ImuSamples& accel, double max_accel_gap_s = 0.1,
                           int* dropped = nullptr);

// The IMU of a sequence folder: the separate streams of `format` (paths relative to `root`) when
// given, else `combined` ("" = none) in `format`'s columns. Logs what it read under `name`, and warns
// when a file gives no sample. `files` (optional) gets the paths read.
ImuSamples LoadSequenceImu(const std::string& root, const std::string& combined, const ImuFileFormat& format,
                           const std::string& name, std::vector<std::string>* files = nullptr);

}  // namespace mmvo
