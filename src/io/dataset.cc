#include "mmvo/io/dataset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <tuple>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"
#include "mmvo/io/indoormcd_dataset.h"
#include "mmvo/io/tum_dataset.h"

namespace mmvo {
namespace {

namespace fs = std::filesystem;

void RequireSorted(const std::vector<double>& t, const char* which) {
  for (size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] >= t[i - 1])) {
      throw InvalidInput(std::string("AssociateTimestamps: stamps of '") + which + "' are not sorted at index " +
                         std::to_string(i));
    }
  }
}

}  // namespace

double NanosecondsToSeconds(uint64_t ns) {
  // glibc's strtod rounds correctly; the double sum of whole and fractional seconds does not.
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%llu.%09llu", static_cast<unsigned long long>(ns / 1000000000u),
                static_cast<unsigned long long>(ns % 1000000000u));
  return std::strtod(buf, nullptr);
}

void DatasetOptions::Visit(OptionVisitor& v) {
  v.Field("format", &format, "dataset layout", {"auto", "tum", "indoormcd"});
  v.Field("max_association_diff_s", &max_association_diff_s, "max colour/depth time difference [s]",
          Range{0.0, 1.0, true});
  v.Field("on_corrupt_frame", &on_corrupt_frame, "what the replay does with an unreadable frame", {"skip", "stop"});
  v.Field("unpaired_color", &unpaired_color, "colour images without depth partner: keep (no depth) or drop",
          {"keep", "drop"});
  v.Field("indoormcd_camera", &indoormcd_camera, "IndoorMCD camera sub-folder (left, front, right)");
  v.Field("indoormcd_color_dir", &indoormcd_color_dir, "IndoorMCD colour folder under <camera>/");
  v.Field("indoormcd_depth_dir", &indoormcd_depth_dir, "IndoorMCD depth folder under <camera>/");
  v.Field("indoormcd_calibration", &indoormcd_calibration,
          "IndoorMCD camera YAML (\"\" = <seq>/<camera>/camera.yaml if present)");
  v.Field("indoormcd_imu_file", &indoormcd_imu_file, "IndoorMCD IMU file (\"\" = <seq>/imu.txt if present)");
  v.Field("indoormcd_gt_file", &indoormcd_gt_file, "IndoorMCD ground truth relative to <seq> (\"\" = none)");
  v.Field("indoormcd_gt_header_lines", &indoormcd_gt_header_lines, "header lines of the ground truth",
          Range::Closed(0, 1000));
  v.Nested("imu", &imu);
  v.Field("max_image_pixels", &max_image_pixels,
          "largest width x height an image header may declare; larger ones are corrupt frames",
          Range::Closed(1, 1000000000));
}

void DatasetOptions::Validate() const {
  DatasetOptions copy = *this;
  CheckRanges(VisitOf(&copy), "dataset");
  imu.Validate();
  if (indoormcd_camera.empty()) throw ConfigError("dataset: indoormcd_camera must not be empty");
  if (indoormcd_color_dir.empty()) throw ConfigError("dataset: indoormcd_color_dir must not be empty");
  if (indoormcd_depth_dir.empty()) throw ConfigError("dataset: indoormcd_depth_dir must not be empty");
  if (indoormcd_color_dir == indoormcd_depth_dir) {
    throw ConfigError("dataset: indoormcd_depth_dir must differ from indoormcd_color_dir ('" + indoormcd_color_dir +
                      "')");
  }
}

std::string DetectDatasetFormat(const std::string& dir, const DatasetOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(dir, 0, "sequence folder not found");
  const fs::path rgb_list = fs::path(dir) / "rgb.txt";
  const fs::path color_dir = fs::path(dir) / options.indoormcd_camera / options.indoormcd_color_dir;
  if (fs::is_regular_file(rgb_list, ec)) return "tum";
  if (fs::is_directory(color_dir, ec)) return "indoormcd";
  throw IoError(dir, 0,
                "unknown dataset layout: found neither " + rgb_list.string() + " (TUM RGB-D) nor " +
                    color_dir.string() + " (IndoorMCD)");
}

std::unique_ptr<SequenceReader> OpenSequence(const std::string& dir, const DatasetOptions& options,
                                             double depth_scale) {
  options.Validate();
  const std::string format = options.format == "auto" ? DetectDatasetFormat(dir, options) : options.format;
  if (format == "tum") return OpenTumSequence(dir, options, depth_scale);
  return OpenIndoorMcdSequence(dir, options, depth_scale);
}

std::vector<std::pair<size_t, size_t>> AssociateTimestamps(const std::vector<double>& a, const std::vector<double>& b,
                                                           double max_diff_s) {
  RequireSorted(a, "a");
  RequireSorted(b, "b");
  // Only pairs inside the window are candidates, so this stays linear in practice.
  std::vector<std::tuple<double, size_t, size_t>> candidates;
  size_t first_b = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    while (first_b < b.size() && b[first_b] < a[i] - max_diff_s) ++first_b;
    for (size_t j = first_b; j < b.size() && b[j] <= a[i] + max_diff_s; ++j) {
      const double diff = std::abs(a[i] - b[j]);
      if (diff <= max_diff_s) candidates.emplace_back(diff, i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> used_a(a.size(), false), used_b(b.size(), false);
  std::vector<std::pair<size_t, size_t>> out;
  for (const auto& [diff, i, j] : candidates) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = true;
    out.emplace_back(i, j);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace mmvo
