#include "tracking/frame_extraction.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>

#include "mmvo/core/error.h"
#include "mmvo/core/timing.h"

namespace mmvo {

namespace {

bool UsesGfttSizes(const TrackerOptions& o) {
  const auto& d = o.features.detectors;
  return o.scoring.method == "fef2" && o.scoring.fef2.approximate_gftt_sizes &&
         std::find(d.begin(), d.end(), "gftt") != d.end() && std::find(d.begin(), d.end(), "orb") != d.end();
}

}  // namespace

FrameExtraction::FrameExtraction(const TrackerOptions& options, const PinholeCamera& camera)
    : camera_(camera), extractor_(options.features) {
  if (UsesGfttSizes(options)) sizer_ = std::make_unique<GfttSizer>(options.scoring.fef2, options.features.orb);
}

void FrameExtraction::Reset() {
  if (sizer_) sizer_->Reset();
}

void FrameExtraction::WarmUp() {
  cv::Mat texture(camera_.height(), camera_.width(), CV_8UC1);
  cv::RNG rng(1);
  rng.fill(texture, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(texture, texture, cv::Size(5, 5), 1.5);
  // Without the sizer: its previous-frame prior must stay untouched.
  extractor_.Extract(texture);
}

PreparedFrame FrameExtraction::Prepare(const RgbdFrame& frame, BudgetController* budget) {
  if (frame.color.type() != CV_8UC3) throw InvalidInput("Tracker::Track: colour image must be CV_8UC3 (BGR)");
  // A frame without depth (empty depth_raw) is tracked but cannot become a keyframe.
  if (!frame.depth_raw.empty() && frame.depth_raw.type() != CV_16UC1) {
    throw InvalidInput("Tracker::Track: depth image must be CV_16UC1");
  }
  if ((!frame.depth_raw.empty() && frame.color.size() != frame.depth_raw.size()) ||
      frame.color.cols != camera_.width() || frame.color.rows != camera_.height()) {
    throw InvalidInput("Tracker::Track: frame " + std::to_string(frame.index) + " is " +
                       std::to_string(frame.color.cols) + "x" + std::to_string(frame.color.rows) + ", the camera is " +
                       std::to_string(camera_.width()) + "x" + std::to_string(camera_.height()));
  }
  PreparedFrame p;
  p.frame = frame;
  const Stopwatch sw;
  cv::Mat gray;
  cv::cvtColor(frame.color, gray, cv::COLOR_BGR2GRAY);
  // Counted while extracting (also when it throws), for the map's background bundle adjustment.
  struct Extracting {
    explicit Extracting(std::atomic<int>* n) : n_(n) { ++*n_; }
    ~Extracting() { --*n_; }
    std::atomic<int>* n_;
  } extracting(&extracting_);
  if (budget) {
    BudgetPlan plan = budget->Plan(frame.timestamp_s);
    p.features = extractor_.Extract(gray, &p.stage_ms, sizer_.get(), &plan.extraction);
    p.stages_run = std::move(plan.stages_run);
    p.feature_scale = plan.extraction.feature_scale;
    p.budget_ms = plan.budget_ms;
  } else {
    p.features = extractor_.Extract(gray, &p.stage_ms, sizer_.get());
    for (const auto& set : p.features.points) p.stages_run.push_back(set.detector);
    for (const auto& set : p.features.lines) p.stages_run.push_back(set.detector);
  }
  p.stage_ms["extraction"] = sw.ElapsedMs();
  return p;
}

}  // namespace mmvo
