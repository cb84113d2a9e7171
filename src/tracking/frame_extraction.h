// Internal: the tracker's extraction half (Tracker::Prepare): the frame checked against the camera,
// its features extracted (with FEF²'s GFTT sizes when configured) as the time budget plans them.
// It shares nothing with the tracking half but the budget controller (behind its own mutex) and
// the count of frames being extracted, which the map's background bundle adjustment waits on.
#pragma once

#include <atomic>
#include <memory>

#include "mmvo/core/camera.h"
#include "mmvo/core/frame.h"
#include "mmvo/features/extractor.h"
#include "mmvo/fef2/gftt_sizer.h"
#include "mmvo/tracking/frame_processor.h"
#include "mmvo/tracking/tracker_options.h"
#include "tracking/budget_controller.h"

namespace mmvo {

class FrameExtraction {
 public:
  FrameExtraction(const TrackerOptions& options, const PinholeCamera& camera);

  // Throws InvalidInput for a frame of the wrong type or size. `budget` may be null (no budget).
  PreparedFrame Prepare(const RgbdFrame& frame, BudgetController* budget);
  // Runs the extraction once on a synthetic texture (first-use allocations; changes no result).
  void WarmUp();
  // Forgets the GFTT sizer's previous-frame prior (a new stream).
  void Reset();
  // Frames being extracted now (0 or 1).
  const std::atomic<int>* extracting() const { return &extracting_; }

 private:
  PinholeCamera camera_;
  FeatureExtractor extractor_;
  std::unique_ptr<GfttSizer> sizer_;  // FEF²'s GFTT sizes; carries the previous frame's oFAST size
  std::atomic<int> extracting_{0};
};

}  // namespace mmvo
