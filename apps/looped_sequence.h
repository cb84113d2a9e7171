// A recorded sequence played K times in a row (mmvo_bench --loops K: long runs, the soak of
// ./scripts/check.sh, without rendering). Pass k is reopened from disk and its frame, IMU and
// ground-truth stamps are shifted by k x (the span of all its stamps + 1 s), so that time keeps
// increasing; the camera jumps back to the start, which the tracker handles as it would (a loss of
// tracking and a new origin, or tracking on).
#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mmvo/core/error.h"
#include "mmvo/io/sequence.h"

namespace mmvo_cli {

class LoopedSequence final : public mmvo::SequenceReader {
 public:
  using Opener = std::function<std::unique_ptr<mmvo::SequenceReader>()>;
  LoopedSequence(Opener open, int loops) : open_(std::move(open)), loops_(loops), current_(open_()) {
    const std::vector<double> t = current_->FrameTimestamps();
    if (t.empty()) throw mmvo::InvalidInput("--loops: the sequence has no frames");
    // The shift covers everything stamped (IMU and ground truth may start before the first frame
    // and end after the last), plus 1 s.
    double lo = t.front(), hi = t.back();
    for (const mmvo::ImuSample& m : current_->Imu()) lo = std::min(lo, m.timestamp_s), hi = std::max(hi, m.timestamp_s);
    for (const mmvo::StampedPose& p : current_->GroundTruth())
      lo = std::min(lo, p.timestamp_s), hi = std::max(hi, p.timestamp_s);
    period_s_ = hi - lo + 1.0;
    for (int k = 0; k < loops_; ++k) {
      for (double s : t) stamps_.push_back(s + k * period_s_);
      for (mmvo::ImuSample m : current_->Imu()) {
        m.timestamp_s += k * period_s_;
        imu_.push_back(m);
      }
      for (mmvo::StampedPose p : current_->GroundTruth()) {
        p.timestamp_s += k * period_s_;
        ground_truth_.push_back(p);
      }
    }
  }

  std::string Name() const override { return current_->Name() + " x" + std::to_string(loops_); }
  int NumFrames() const override { return static_cast<int>(stamps_.size()); }
  mmvo::ReadResult Next(mmvo::RgbdFrame* frame) override {
    for (;;) {
      const mmvo::ReadResult r = current_->Next(frame);
      if (r.status == mmvo::ReadStatus::kEnd) {
        if (++pass_ >= loops_) return r;
        current_ = open_();
        continue;
      }
      if (r.status == mmvo::ReadStatus::kOk) {
        frame->timestamp_s += pass_ * period_s_;
        frame->depth_timestamp_s += pass_ * period_s_;
        frame->index += pass_ * static_cast<int>(stamps_.size() / loops_);
      }
      return r;
    }
  }
  const mmvo::Trajectory& GroundTruth() const override { return ground_truth_; }
  const mmvo::ImuSamples& Imu() const override { return imu_; }
  std::vector<double> FrameTimestamps() const override { return stamps_; }
  std::string CalibrationFile() const override { return current_->CalibrationFile(); }
  bool EmbeddedCamera(mmvo::CameraOptions* camera) const override { return current_->EmbeddedCamera(camera); }

 private:
  Opener open_;
  int loops_;
  int pass_ = 0;
  std::unique_ptr<mmvo::SequenceReader> current_;
  double period_s_ = 0.0;
  std::vector<double> stamps_;
  mmvo::ImuSamples imu_;
  mmvo::Trajectory ground_truth_;
};

}  // namespace mmvo_cli
