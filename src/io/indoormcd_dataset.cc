#include "mmvo/io/indoormcd_dataset.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>

#include "io/indexed_sequence.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/io/imu_io.h"
#include "mmvo/io/trajectory_io.h"

namespace mmvo {
namespace {

namespace fs = std::filesystem;

// Strict decimal parse of a nanosecond stamp: digits only, no sign, no overflow.
bool ParseNanoseconds(const std::string& s, uint64_t* ns) {
  if (s.empty()) return false;
  uint64_t v = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
    const uint64_t d = static_cast<uint64_t>(c - '0');
    if (v > (std::numeric_limits<uint64_t>::max() - d) / 10) return false;
    v = v * 10 + d;
  }
  *ns = v;
  return true;
}

struct NsFile {
  uint64_t ns;
  std::string path;
};

// `configured` empty: `fallback` if it exists, else "". Otherwise the configured path (relative to
// the sequence), which must exist.
std::string OptionalFile(const fs::path& root, const std::string& configured, const fs::path& fallback,
                         const std::string& key, const std::string& what) {
  if (configured.empty()) return OptionalSequenceFile(fallback.string(), what) ? fallback.string() : std::string();
  const fs::path p = fs::path(configured).is_absolute() ? fs::path(configured) : root / configured;
  if (!OptionalSequenceFile(p.string(), what + " (dataset." + key + ")")) {
    throw IoError(p.string(), 0, what + " (dataset." + key + ") not found");
  }
  return p.string();
}

}  // namespace

std::vector<StampedFile> ListNanosecondImages(const std::string& folder) {
  RequireDirectory(folder, "image folder");
  std::vector<NsFile> files;
  int ignored = 0;
  std::error_code list_ec;
  const fs::directory_iterator listing(folder, list_ec);
  if (list_ec) throw IoError(folder, 0, "cannot list folder: " + list_ec.message());
  for (const auto& entry : listing) {
    std::error_code ec;
    const fs::path& p = entry.path();
    if (!entry.is_regular_file(ec) || p.extension() != ".png") {
      ++ignored;
      continue;
    }
    uint64_t ns = 0;
    if (!ParseNanoseconds(p.stem().string(), &ns)) {
      throw IoError(p.string(), 0,
                    "image file name is not an integer timestamp in nanoseconds "
                    "(expected <timestamp_ns>.png)");
    }
    files.push_back({ns, p.string()});
  }
  if (ignored > 0) Logger("io")->debug("{}: ignored {} entries that are not .png files", folder, ignored);
  if (files.empty()) throw IoError(folder, 0, "no <timestamp_ns>.png images in folder");

  std::sort(files.begin(), files.end(),
            [](const NsFile& a, const NsFile& b) { return a.ns != b.ns ? a.ns < b.ns : a.path < b.path; });
  std::vector<StampedFile> out;
  out.reserve(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    if (i > 0 && files[i].ns == files[i - 1].ns) {
      throw IoError(files[i].path, 0, "same timestamp as " + files[i - 1].path);
    }
    out.push_back({NanosecondsToSeconds(files[i].ns), files[i].path});
  }
  return out;
}

std::unique_ptr<SequenceReader> OpenIndoorMcdSequence(const std::string& dir, const DatasetOptions& options,
                                                      double depth_scale) {
  options.Validate();
  RequireDirectory(dir, "IndoorMCD sequence folder");
  const fs::path root(dir);
  const fs::path camera_dir = root / options.indoormcd_camera;
  RequireDirectory(camera_dir.string(), "IndoorMCD camera folder (dataset.indoormcd_camera)");
  const fs::path color_dir = camera_dir / options.indoormcd_color_dir;
  const fs::path depth_dir = camera_dir / options.indoormcd_depth_dir;
  RequireDirectory(color_dir.string(), "IndoorMCD colour folder (dataset.indoormcd_color_dir)");
  RequireDirectory(depth_dir.string(), "IndoorMCD depth folder (dataset.indoormcd_depth_dir)");

  SequenceIndex index;
  index.name = SequenceNameOf(dir);
  index.depth_scale = depth_scale;
  index.max_image_pixels = options.max_image_pixels;
  index.frames = AssociateColorDepth(ListNanosecondImages(color_dir.string()), ListNanosecondImages(depth_dir.string()),
                                     options.max_association_diff_s, options.unpaired_color == "keep", index.name,
                                     color_dir.string(), depth_dir.string());

  if (!options.indoormcd_gt_file.empty()) {
    const fs::path gt = fs::path(options.indoormcd_gt_file).is_absolute() ? fs::path(options.indoormcd_gt_file)
                                                                          : root / options.indoormcd_gt_file;
    if (OptionalSequenceFile(gt.string(), "ground truth (dataset.indoormcd_gt_file)")) {
      TrajectoryReadOptions read;
      read.skip_header_lines = options.indoormcd_gt_header_lines;
      index.ground_truth = ReadTumTrajectory(gt.string(), read);
      index.index_files.push_back(gt.string());
    } else {
      Logger("io")->warn("{}: ground truth {} not found (dataset.indoormcd_gt_file); continuing without", index.name,
                         gt.string());
    }
  }

  const std::string imu =
      OptionalFile(root, options.indoormcd_imu_file, root / "imu.txt", "indoormcd_imu_file", "IMU file");
  std::vector<std::string> imu_files;
  index.imu = LoadSequenceImu(root.string(), imu, options.imu, index.name, &imu_files);
  index.index_files.insert(index.index_files.end(), imu_files.begin(), imu_files.end());
  index.calibration_file = OptionalFile(root, options.indoormcd_calibration, camera_dir / "camera.yaml",
                                        "indoormcd_calibration", "calibration file");

  Logger("io")->info("{}: IndoorMCD camera '{}', {} frames, {} ground-truth poses, {} IMU samples{}", index.name,
                     options.indoormcd_camera, index.frames.size(), index.ground_truth.size(), index.imu.size(),
                     index.calibration_file.empty() ? "" : ", calibration " + index.calibration_file);
  return MakeIndexedSequenceReader(std::move(index));
}

}  // namespace mmvo
