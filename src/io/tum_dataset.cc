#include "mmvo/io/tum_dataset.h"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "io/indexed_sequence.h"
#include "io/text_lines.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/io/imu_io.h"
#include "mmvo/io/trajectory_io.h"

namespace mmvo {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::vector<StampedFile> ReadTumImageList(const std::string& list_path, const std::string& dir) {
  if (!OptionalSequenceFile(list_path, "TUM image list")) throw IoError(list_path, 0, "TUM image list not found");
  std::vector<StampedFile> out;
  ForEachDataLine(list_path, 0, [&](const DataLine& line) {
    if (line.fields.size() != 2) {
      throw IoError(list_path, line.number,
                    "expected 2 fields (timestamp filename), found " + std::to_string(line.fields.size()));
    }
    const double t = ParseNumber(line, 0);
    CheckTimestamp(line, 0, t);
    if (!out.empty() && !(t > out.back().timestamp_s)) {
      throw IoError(list_path, line.number, "timestamp " + line.fields[0] + " does not increase");
    }
    out.push_back({t, (fs::path(dir) / line.fields[1]).string()});
  });
  return out;
}

std::unique_ptr<SequenceReader> OpenTumSequence(const std::string& dir, const DatasetOptions& options,
                                                double depth_scale) {
  options.Validate();
  RequireDirectory(dir, "TUM RGB-D sequence folder");
  const fs::path root(dir);
  SequenceIndex index;
  index.name = SequenceNameOf(dir);
  index.depth_scale = depth_scale;
  index.max_image_pixels = options.max_image_pixels;

  const std::string rgb_list = (root / "rgb.txt").string();
  const std::string depth_list = (root / "depth.txt").string();
  const std::vector<StampedFile> color = ReadTumImageList(rgb_list, dir);
  const std::vector<StampedFile> depth = ReadTumImageList(depth_list, dir);
  index.frames = AssociateColorDepth(color, depth, options.max_association_diff_s, options.unpaired_color == "keep",
                                     index.name, rgb_list, depth_list);

  index.index_files = {rgb_list, depth_list};
  const fs::path gt = root / "groundtruth.txt";
  if (OptionalSequenceFile(gt.string(), "ground truth")) {
    index.ground_truth = ReadTumTrajectory(gt.string());
    index.index_files.push_back(gt.string());
  }

  const fs::path imu = root / "imu.txt";
  const fs::path accel = root / "accelerometer.txt";
  const bool has_imu = OptionalSequenceFile(imu.string(), "IMU file");
  if (!options.imu.gyro_file.empty() || has_imu) {
    std::vector<std::string> files;
    index.imu = LoadSequenceImu(root.string(), has_imu ? imu.string() : "", options.imu, index.name, &files);
    index.index_files.insert(index.index_files.end(), files.begin(), files.end());
  } else if (OptionalSequenceFile(accel.string(), "accelerometer file")) {
    index.imu = ReadAccelerometerFile(accel.string());
    index.index_files.push_back(accel.string());
  }

  const fs::path calibration = root / "camera.yaml";
  if (OptionalSequenceFile(calibration.string(), "calibration file")) index.calibration_file = calibration.string();

  Logger("io")->info("{}: TUM RGB-D, {} frames, {} ground-truth poses, {} IMU samples{}", index.name,
                     index.frames.size(), index.ground_truth.size(), index.imu.size(),
                     index.calibration_file.empty() ? "" : ", calibration " + index.calibration_file);
  return MakeIndexedSequenceReader(std::move(index));
}

}  // namespace mmvo
