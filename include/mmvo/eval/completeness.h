// Completeness ratio (SPEC §9): estimated poses / frames of the sequence that have ground truth.
#pragma once

#include <string>
#include <vector>

namespace mmvo {

// Frame timestamps of a sequence: `path` is a TUM-layout folder (its rgb.txt is read) or an rgb
// list file itself (`timestamp filename` lines, '#' comments). IoError names the file and line.
std::vector<double> ReadFrameStamps(const std::string& path);

struct CompletenessResult {
  int frames = 0;                  // frames in the list
  int frames_with_gt = 0;          // frames with a ground-truth stamp within max_diff_s
  int counted_poses = 0;           // estimate poses associated (one-to-one) with such a frame
  double ratio = 0.0;              // counted_poses / frames_with_gt (0 when no frame has GT)
  std::vector<bool> pose_counted;  // per estimate pose
};

CompletenessResult ComputeCompleteness(const std::vector<double>& frame_stamps_s,
                                       const std::vector<double>& gt_stamps_s, const std::vector<double>& est_stamps_s,
                                       double max_diff_s);

}  // namespace mmvo
