// Internal: the part both dataset readers share. A dataset reader turns its folder layout into a
// SequenceIndex (associated image paths, ground truth, IMU, calibration) and the generic reader
// below streams the images from it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mmvo/core/frame.h"
#include "mmvo/core/pose.h"
#include "mmvo/io/dataset.h"
#include "mmvo/io/sequence.h"

namespace mmvo {

struct IndexedFrame {
  StampedFile color;
  StampedFile depth;
};

struct SequenceIndex {
  std::string name;
  std::vector<IndexedFrame> frames;  // in colour-time order
  Trajectory ground_truth;
  ImuSamples imu;
  std::string calibration_file;          // "" when the sequence has none
  std::vector<std::string> index_files;  // lists, ground truth, IMU files read (InputFiles, with the images)
  double depth_scale = 5000.0;           // raw units per metre
  long max_image_pixels = 40000000;      // DatasetOptions::max_image_pixels
};

// Pairs colour and depth images by AssociateTimestamps; colour images without a partner are kept
// with an empty depth entry (`keep_unpaired`) or dropped, and counted in the info log
// ("<sequence>: ..."). Throws IoError when no pair is found, naming `color_source` and
// `depth_source` (the list files or folders).
std::vector<IndexedFrame> AssociateColorDepth(const std::vector<StampedFile>& color,
                                              const std::vector<StampedFile>& depth, double max_diff_s,
                                              bool keep_unpaired, const std::string& sequence,
                                              const std::string& color_source, const std::string& depth_source);

// The folder name of `dir` (trailing slashes ignored), used as the sequence name.
std::string SequenceNameOf(const std::string& dir);

// Throws IoError "<path>: <what> not found" unless `path` is an existing directory.
void RequireDirectory(const std::string& path, const std::string& what);

// An optional file of a sequence: true when `path` is a regular file, false when nothing is there;
// anything else (a directory, a device, a FIFO) is an IoError "<path>: <what> is a directory", never
// silently taken for "absent".
bool OptionalSequenceFile(const std::string& path, const std::string& what);

// Streams the frames of `index`. Throws InvalidInput for a non-positive depth scale.
std::unique_ptr<SequenceReader> MakeIndexedSequenceReader(SequenceIndex index);

}  // namespace mmvo
