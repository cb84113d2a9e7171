// Opening a recorded RGB-D sequence folder (TUM RGB-D or IndoorMCD layout) as a streaming
// SequenceReader. The `dataset:` section of the pipeline YAML is DatasetOptions.
//
// Both readers read their index files (image lists, ground truth, IMU) when they are opened and
// throw IoError naming the file (and line) for anything missing or malformed; images are loaded one
// frame at a time in Next(), which reports a bad image as kCorrupt and moves on. A reader is not
// thread-safe: one consumer calls Next().
//
// Image checks in Next(): missing, empty, truncated (PNG chunk stream checked up to IEND) or
// undecodable files, depth not CV_16UC1, colour not 8-bit, colour/depth sizes that differ -> kCorrupt
// with a message naming the file(s). A 1-channel colour image is accepted and converted to BGR with a
// warning (the feature stages work on gray anyway, so rejecting it would lose usable frames); a
// 4-channel one loses its alpha.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mmvo/core/options.h"
#include "mmvo/io/imu_io.h"
#include "mmvo/io/sequence.h"

namespace mmvo {

struct DatasetOptions {
  std::string format = "auto";            // auto | tum | indoormcd
  double max_association_diff_s = 0.02;   // max |t_colour - t_depth| for a colour/depth pair [s]
  std::string on_corrupt_frame = "skip";  // skip | stop; applied by the caller (replay tool)
  // Colour images without a depth image within max_association_diff_s: `drop` them as TUM's
  // associate tool does, or `keep` them as frames with an empty depth (the tracker still estimates
  // their pose; they cannot become keyframes). MMVO's pipeline configurations keep them.
  std::string unpaired_color = "drop";
  std::string indoormcd_camera = "front";     // camera sub-folder of an IndoorMCD sequence
  std::string indoormcd_color_dir = "rgb";    // colour images under <seq>/<camera>/
  std::string indoormcd_depth_dir = "depth";  // 16-bit depth images under <seq>/<camera>/
  std::string indoormcd_calibration;          // camera YAML; "" = <seq>/<camera>/camera.yaml if present
  std::string indoormcd_imu_file;             // IMU file; "" = <seq>/imu.txt if present
  std::string indoormcd_gt_file = "gt.txt";   // ground truth relative to <seq>; "" = none
  int indoormcd_gt_header_lines = 2;          // header lines skipped at the top of the ground truth
  ImuFileFormat imu;                          // section `imu:`: columns, units, separate gyro / accelerometer files
  // An image whose header declares more pixels is a corrupt frame, refused before its decoder
  // allocates (a 20000x20000 "image bomb" of a few KB would take 1.2 GB).
  int max_image_pixels = 40000000;

  void Visit(OptionVisitor& v);
  void Validate() const;  // throws ConfigError naming the key
};

// An image file with its timestamp, as listed by a dataset index (TUM rgb.txt, IndoorMCD file names).
struct StampedFile {
  double timestamp_s = 0.0;
  std::string path;  // as it will be opened (joined with the sequence folder)
};

// Seconds of an integer nanosecond stamp, as the nearest double to the exact decimal: the value a
// text reader gets from the same instant written with up to 9 decimals (IndoorMCD file names,
// rosbag stamps and TUM lists agree to the bit).
double NanosecondsToSeconds(uint64_t ns);

// "tum" if <dir>/rgb.txt exists, "indoormcd" if <dir>/<camera>/<color_dir> exists (names from
// `options`). Throws IoError listing what it looked for otherwise, or when `dir` does not exist.
std::string DetectDatasetFormat(const std::string& dir, const DatasetOptions& options = {});

// Opens the sequence in `dir` (format from options.format, detected when "auto"). `depth_scale` is
// the raw depth units per metre (from the camera file); it is stored in every RgbdFrame.
// Throws ConfigError for bad options, IoError for a missing or malformed index file.
std::unique_ptr<SequenceReader> OpenSequence(const std::string& dir, const DatasetOptions& options, double depth_scale);

// One-to-one nearest-timestamp association of two sorted stamp lists, as the TUM benchmark's
// associate.py does it: all pairs with |a - b| <= max_diff_s, taken greedily by increasing
// difference (ties by index), each element used at most once. Returns (index in a, index in b)
// sorted by the index in a.
std::vector<std::pair<size_t, size_t>> AssociateTimestamps(const std::vector<double>& a, const std::vector<double>& b,
                                                           double max_diff_s);

}  // namespace mmvo
