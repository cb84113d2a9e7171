// Evaluation figure (PNG), in the manner of the thesis's Figures 5.3-5.5: left, the top view of
// ground truth and aligned estimate on the two world axes along which ground truth extends most
// (equal scale); right, the histogram of RPE translational errors with the RMSE marked.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "mmvo/eval/evaluate.h"

namespace mmvo {

struct PlotOptions {
  int width_px = 1200;  // whole image
  int height_px = 600;
  int histogram_bins = 30;
  std::string title;  // optional line above both panels (e.g. the sequence name)
};

// Renders the figure (8-bit BGR, white background).
cv::Mat RenderEvaluationPlot(const EvaluationResult& result, const PlotOptions& options = {});

// Renders and writes a PNG; IoError naming the path when it cannot be written.
void WriteEvaluationPlot(const std::string& path, const EvaluationResult& result, const PlotOptions& options = {});

}  // namespace mmvo
