#include "mmvo/eval/completeness.h"

#include <filesystem>

#include "io/text_lines.h"
#include "mmvo/core/error.h"
#include "mmvo/eval/association.h"

namespace mmvo {

std::vector<double> ReadFrameStamps(const std::string& path) {
  namespace fs = std::filesystem;
  std::string list = path;
  if (fs::is_directory(path)) {
    list = (fs::path(path) / "rgb.txt").string();
    if (!fs::exists(list)) throw IoError(path, 0, "sequence folder has no rgb.txt (TUM layout expected)");
  }
  std::vector<double> stamps;
  ForEachDataLine(list, 0, [&](const DataLine& line) { stamps.push_back(ParseNumber(line, 0)); });
  if (stamps.empty()) throw IoError(list, 0, "frame list has no frames");
  return stamps;
}

CompletenessResult ComputeCompleteness(const std::vector<double>& frame_stamps_s,
                                       const std::vector<double>& gt_stamps_s, const std::vector<double>& est_stamps_s,
                                       double max_diff_s) {
  CompletenessResult result;
  result.frames = static_cast<int>(frame_stamps_s.size());
  const std::vector<bool> frame_has_gt = HasStampWithin(frame_stamps_s, gt_stamps_s, max_diff_s);
  for (const bool has : frame_has_gt) result.frames_with_gt += has ? 1 : 0;
  result.pose_counted.assign(est_stamps_s.size(), false);
  for (const StampMatch& m : AssociateStamps(est_stamps_s, frame_stamps_s, max_diff_s)) {
    if (!frame_has_gt[m.b]) continue;
    result.pose_counted[m.a] = true;
    ++result.counted_poses;
  }
  result.ratio = result.frames_with_gt > 0 ? static_cast<double>(result.counted_poses) / result.frames_with_gt : 0.0;
  return result;
}

}  // namespace mmvo
