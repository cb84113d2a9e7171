// Long runs from a short recording without rendering (mmvo_bench --loops K, the soak of
// ./scripts/check.sh):
//  - LoopedSequence plays it K times in a row. Pass k is reopened from disk and its frame, IMU and
//    ground-truth stamps are shifted by k x (the span of all its stamps + 1 s), so that time keeps
//    increasing; the camera jumps back to the start, which the tracker handles as it would (a loss
//    of tracking and a new origin, or tracking on).
//  - BouncedSequence (--bounce) plays it forward, backward, forward, ... with no jump: one
//    continuous camera path over the same ground, so that the map, its window and the bundle
//    adjustment grow as on a long sequence.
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

// Pass 0 plays frames 0..N-1, pass 1 N-2..0, pass 2 1..N-1, ... (the turning frame is not
// repeated): N + (K-1)(N-1) frames. With t0 and t1 the first and last frame stamps and P = 2 (t1 -
// t0), a stamp t of pass k = 2m is t + m P and of pass k = 2m + 1 is 2 t1 - t + m P, so time runs
// on at the recorded frame intervals. IMU samples and ground truth within [t0, t1] are mapped the
// same way; in a backward pass the gyro's rate changes sign (the accelerometer's specific force
// does not: acceleration is even under time reversal). Backward passes play a rolling-shutter
// camera's rows in the wrong time order, which the compensation cannot know: their poses are a
// little less accurate than a forward pass's. The frames are decoded once and kept in memory
// (~1.5 MB each at VGA), so that backward passes need no random access to the recording.
class BouncedSequence final : public mmvo::SequenceReader {
 public:
  BouncedSequence(std::unique_ptr<mmvo::SequenceReader> reader, int passes) : passes_(passes) {
    name_ = reader->Name() + " bounced x" + std::to_string(passes);
    calibration_ = reader->CalibrationFile();
    has_camera_ = reader->EmbeddedCamera(&camera_);
    const std::vector<double> t = reader->FrameTimestamps();
    if (t.size() < 2) throw mmvo::InvalidInput("--bounce: the sequence needs at least 2 frames");
    mmvo::RgbdFrame f;
    for (;;) {
      const mmvo::ReadResult r = reader->Next(&f);
      if (r.status == mmvo::ReadStatus::kEnd) break;
      if (r.status == mmvo::ReadStatus::kCorrupt) throw mmvo::InvalidInput("--bounce: " + r.error);
      frames_.push_back(f);
      f = mmvo::RgbdFrame{};
    }
    if (frames_.size() < 2) throw mmvo::InvalidInput("--bounce: the sequence needs at least 2 readable frames");
    const double t0 = frames_.front().timestamp_s, t1 = frames_.back().timestamp_s;
    period_s_ = 2.0 * (t1 - t0);
    const int n = static_cast<int>(frames_.size());
    for (int k = 0; k < passes_; ++k) {
      const bool backward = k % 2 == 1;
      for (int j = 0; j < n; ++j) {
        const int i = backward ? n - 1 - j : j;
        if (k > 0 && j == 0) continue;  // the turning frame, already played
        order_.push_back(i);
        stamps_.push_back(Map(frames_[i].timestamp_s, k, t1));
      }
      // IMU and ground truth: pass k covers [t0, t1] of the recording, in its direction.
      std::vector<mmvo::ImuSample> imu;
      for (mmvo::ImuSample m : reader->Imu()) {
        if (m.timestamp_s < t0 || m.timestamp_s > t1) continue;
        m.timestamp_s = Map(m.timestamp_s, k, t1);
        if (backward) m.gyro_rad_s = -m.gyro_rad_s;
        imu.push_back(m);
      }
      mmvo::Trajectory gt;
      for (mmvo::StampedPose p : reader->GroundTruth()) {
        if (p.timestamp_s < t0 || p.timestamp_s > t1) continue;
        p.timestamp_s = Map(p.timestamp_s, k, t1);
        gt.push_back(p);
      }
      if (backward) std::reverse(imu.begin(), imu.end()), std::reverse(gt.begin(), gt.end());
      // The turning instant belongs to the pass before.
      const double start = k == 0 ? -1e300 : Map(backward ? t1 : t0, k, t1);
      for (const mmvo::ImuSample& m : imu) {
        if (m.timestamp_s > start) imu_.push_back(m);
      }
      for (const mmvo::StampedPose& p : gt) {
        if (p.timestamp_s > start) ground_truth_.push_back(p);
      }
    }
  }

  std::string Name() const override { return name_; }
  int NumFrames() const override { return static_cast<int>(order_.size()); }
  mmvo::ReadResult Next(mmvo::RgbdFrame* frame) override {
    if (next_ >= order_.size()) return {mmvo::ReadStatus::kEnd, ""};
    const mmvo::RgbdFrame& f = frames_[order_[next_]];
    *frame = f;  // the images are shared, not copied; the tracker does not write into them
    frame->index = static_cast<int>(next_);
    frame->timestamp_s = stamps_[next_];
    frame->depth_timestamp_s = stamps_[next_] + (f.depth_timestamp_s - f.timestamp_s) * (Backward(next_) ? -1 : 1);
    ++next_;
    return {mmvo::ReadStatus::kOk, ""};
  }
  const mmvo::Trajectory& GroundTruth() const override { return ground_truth_; }
  const mmvo::ImuSamples& Imu() const override { return imu_; }
  std::vector<double> FrameTimestamps() const override { return stamps_; }
  std::string CalibrationFile() const override { return calibration_; }
  bool EmbeddedCamera(mmvo::CameraOptions* camera) const override {
    if (has_camera_) *camera = camera_;
    return has_camera_;
  }

 private:
  double Map(double t, int pass, double t1) const {
    const int m = pass / 2;
    return pass % 2 == 0 ? t + m * period_s_ : 2.0 * t1 - t + m * period_s_;
  }
  // Frame `k` of the run lies in a backward pass.
  bool Backward(size_t k) const {
    const size_t n = frames_.size();
    return k >= n && ((k - n) / (n - 1)) % 2 == 0;
  }

  int passes_;
  std::string name_, calibration_;
  bool has_camera_ = false;
  mmvo::CameraOptions camera_;
  std::vector<mmvo::RgbdFrame> frames_;  // decoded once
  double period_s_ = 0.0;
  std::vector<int> order_;  // frames_ index of each frame of the run
  std::vector<double> stamps_;
  size_t next_ = 0;
  mmvo::ImuSamples imu_;
  mmvo::Trajectory ground_truth_;
};

}  // namespace mmvo_cli
