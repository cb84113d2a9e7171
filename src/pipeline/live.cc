#include "mmvo/pipeline/live.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <limits>
#include <mutex>
#include <sstream>
#include <vector>

#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/timing.h"
#include "pipeline/frame_loop.h"
#include "pipeline/frame_pipeline.h"

namespace mmvo {

namespace {

// IMU samples from the driver's thread to Run's, handed over frame by frame.
class ImuQueue {
 public:
  void Push(const ImuSample& s) {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      samples_.push_back(s);
      newest_s_ = std::max(newest_s_, s.timestamp_s);
      any_ = true;
    }
    cv_.notify_all();
  }

  void Close() {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      closed_ = true;
    }
    cv_.notify_all();
  }

  // Every sample up to the first one at or after t_imu (waiting up to wait_ms for it when the feed
  // has an IMU at all), handed to `processor` in arrival order.
  void Until(double t_imu, FrameProcessor& processor, double wait_ms) {
    std::vector<ImuSample> take;
    {
      std::unique_lock<std::mutex> lock(mu_);
      if (any_ && wait_ms > 0.0) {
        cv_.wait_for(lock, std::chrono::duration<double, std::milli>(wait_ms),
                     [&] { return closed_ || newest_s_ >= t_imu; });
      }
      while (!samples_.empty()) {
        take.push_back(samples_.front());
        samples_.pop_front();
        if (take.back().timestamp_s >= t_imu) break;
      }
    }
    for (const ImuSample& s : take) processor.AddImu(s);
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<ImuSample> samples_;
  double newest_s_ = -std::numeric_limits<double>::infinity();
  bool any_ = false;
  bool closed_ = false;
};

std::string Seconds(double t) {
  std::ostringstream os;
  os.precision(6);
  os << std::fixed << t;
  return os.str();
}

}  // namespace

void LiveOptions::Validate() const {
  if (policy != "latest" && policy != "queue") {
    throw ConfigError("live.policy: unknown value '" + policy + "' (latest, queue)");
  }
  if (queue_frames < 1) throw ConfigError("live.queue_frames: must be >= 1, got " + std::to_string(queue_frames));
  // Bounded: a wait of 1e300 ms would overflow the clock's duration (and no IMU is that late).
  if (!(imu_wait_ms >= 0.0 && imu_wait_ms <= 10000.0)) {
    throw ConfigError("live.imu_wait_ms: must be in [0, 10000], got " + std::to_string(imu_wait_ms));
  }
}

struct LiveTracking::Impl {
  Impl(FrameProcessor& p, const LiveOptions& o) : processor(p), options(o) {}
  FrameProcessor& processor;
  LiveOptions options;
  ImuQueue imu;
  std::mutex push_mu;
  int accepted = 0;
  double last_stamp_s = -std::numeric_limits<double>::infinity();
  std::atomic<int> rejected{0};
  bool ran = false;
  std::unique_ptr<PushedFrameSource> source;  // last: its thread uses the processor
};

LiveTracking::LiveTracking(FrameProcessor& processor, const LiveOptions& options) {
  options.Validate();
  impl_ = std::make_unique<Impl>(processor, options);
  // Frames come from a live feed: nothing may delay them (background bundle adjustment), and the
  // first ones must not pay for first-use allocations.
  processor.SetConcurrentMapping(true);
  processor.SetRealtime(true);
  processor.WarmUp();
  impl_->source = MakePushedFrameSource(processor, options.policy == "latest", options.queue_frames);
}

LiveTracking::~LiveTracking() {
  Close();
  impl_->source.reset();
}

bool LiveTracking::PushFrame(RgbdFrame frame, std::string* why) {
  Impl& m = *impl_;
  const std::lock_guard<std::mutex> lock(m.push_mu);
  std::string reason;
  if (!std::isfinite(frame.timestamp_s)) {
    reason = "its stamp is not a finite number";
  } else if (!(frame.timestamp_s > m.last_stamp_s)) {
    reason = "its stamp " + Seconds(frame.timestamp_s) + " s is not after the previous frame's " +
             Seconds(m.last_stamp_s) + " s";
  }
  if (reason.empty()) {
    const double t = frame.timestamp_s;
    frame.index = m.accepted;
    if (m.source->Push(std::move(frame), m.accepted)) {
      ++m.accepted;
      m.last_stamp_s = t;
      return true;
    }
    reason = "the live feed is closed";
  }
  ++m.rejected;
  if (why) *why = reason;
  return false;
}

void LiveTracking::PushImu(const ImuSample& sample) { impl_->imu.Push(sample); }

void LiveTracking::Close() {
  impl_->source->Finish();
  impl_->imu.Close();
}

int LiveTracking::RejectedFrames() const { return impl_->rejected.load(); }

ReplaySummary LiveTracking::Run(const Callback& callback, const std::atomic<bool>* stop) {
  Impl& m = *impl_;
  if (m.ran) throw InvalidInput("LiveTracking::Run: called twice");
  m.ran = true;
  ReplaySummary summary;
  summary.sequence = "live";
  summary.mode = "live-" + m.options.policy;
  const Stopwatch wall;
  FrameLoopHooks hooks;
  hooks.keep_samples = m.options.keep_timings;
  hooks.imu = [&](double t_s, FrameProcessor& p) { m.imu.Until(t_s + p.ImuTimeOffsetS(), p, m.options.imu_wait_ms); };
  // A tracked frame goes to the callback as soon as its pose is out (before a keyframe's map
  // insertion), a dropped one when the loop passes it.
  const auto deliver = [&](const ReplayItem& item, const FrameResult* r) {
    if (!callback) return;
    LiveFrameInfo info;
    info.position = item.position;
    info.timestamp_s = item.timestamp_s;
    info.dropped = item.kind == ReplayItem::Kind::kDropped;
    if (r != nullptr) info.latency_ms = m.source->NowMs() - item.arrival_ms;
    callback(r, info);
  };
  hooks.on_pose = [&](const ReplayItem& item, const FrameResult& r) { deliver(item, &r); };
  hooks.on_item = [&](const ReplayItem& item, const FrameResult* r, const ReplaySummary&) {
    if (r == nullptr) deliver(item, nullptr);
  };
  RunFrameLoop(*m.source, m.processor, false, stop, hooks, &summary, nullptr);
  summary.sequence_frames = m.accepted;
  summary.wall_s = wall.ElapsedMs() / 1000.0;
  summary.imu = m.processor.Imu();
  return summary;
}

}  // namespace mmvo
