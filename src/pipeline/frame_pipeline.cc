#include "pipeline/frame_pipeline.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

#include "core/thread_priority.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"

namespace mmvo {

namespace {

using Clock = std::chrono::steady_clock;

// An ordered hand-over between two threads: items in sequence order, of which at most a given
// number are frames (the notes — corrupt, dropped — carry no images and never wait). The producer
// ends it with Finish; an error travels behind the items before it. Stop (from the destructor of a
// source) wakes every waiting call.
class Channel {
 public:
  // Producer: waits until fewer than `max_frames` frames are queued. False once stopped.
  bool WaitForRoom(int max_frames) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return stopped_ || frames_ < max_frames; });
    return !stopped_;
  }

  void Push(ReplayItem item) {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      if (item.kind == ReplayItem::Kind::kFrame) ++frames_;
      items_.push_back(std::move(item));
    }
    cv_.notify_all();
  }

  // Mailbox of a live camera: a frame still waiting becomes a `dropped` note (its images freed) and
  // the new frame takes its turn, so at most one frame waits.
  void PostLatest(ReplayItem item) {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      for (ReplayItem& waiting : items_) {
        if (waiting.kind != ReplayItem::Kind::kFrame) continue;
        waiting.kind = ReplayItem::Kind::kDropped;
        waiting.prepared = PreparedFrame();
        --frames_;
      }
      ++frames_;
      items_.push_back(std::move(item));
    }
    cv_.notify_all();
  }

  void Finish(std::exception_ptr error = nullptr) {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      finished_ = true;
      error_ = std::move(error);
    }
    cv_.notify_all();
  }

  void Stop() {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      stopped_ = true;
    }
    cv_.notify_all();
  }

  bool Stopped() {
    const std::lock_guard<std::mutex> lock(mu_);
    return stopped_;
  }

  // Consumer: the next item. False at the end or once stopped; the producer's error is rethrown
  // when every item before it has been taken.
  bool Pop(ReplayItem* item) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return stopped_ || finished_ || !items_.empty(); });
    if (stopped_) return false;
    if (items_.empty()) {
      if (error_) std::rethrow_exception(error_);
      return false;
    }
    *item = std::move(items_.front());
    items_.pop_front();
    if (item->kind == ReplayItem::Kind::kFrame) --frames_;
    lock.unlock();
    cv_.notify_all();
    return true;
  }

  // Waits until `n` frames are queued, the producer has finished or the channel is stopped.
  void WaitForFrames(int n) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return stopped_ || finished_ || frames_ >= n; });
  }

  // Sleeps until `t` unless stopped first; false once stopped.
  bool SleepUntil(Clock::time_point t) {
    std::unique_lock<std::mutex> lock(mu_);
    return !cv_.wait_until(lock, t, [&] { return stopped_; });
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<ReplayItem> items_;
  int frames_ = 0;
  bool finished_ = false;
  bool stopped_ = false;
  std::exception_ptr error_;
};

// Reads the next position: a frame (raw, in item->prepared.frame) or a corrupt note. False at the end.
bool ReadPosition(SequenceReader& reader, int position, ReplayItem* item) {
  RgbdFrame frame;  // fresh buffers: readers may decode in place, and the last frame may still be in use
  const ReadResult read = reader.Next(&frame);
  if (read.status == ReadStatus::kEnd) return false;
  item->position = position;
  item->timestamp_s = frame.timestamp_s;
  if (read.status == ReadStatus::kCorrupt) {
    item->kind = ReplayItem::Kind::kCorrupt;
    item->error = read.error;
  } else {
    item->kind = ReplayItem::Kind::kFrame;
    item->prepared.frame = std::move(frame);
  }
  return true;
}

void PrepareItem(FrameProcessor& processor, ReplayItem* item) {
  const RgbdFrame frame = std::move(item->prepared.frame);
  try {
    item->prepared = processor.Prepare(frame);
  } catch (const InvalidInput& e) {
    // The processor names sizes and types; the file they came from is the reader's to say.
    if (frame.color_path.empty() || std::string(e.what()).find(frame.color_path) != std::string::npos) throw;
    throw InvalidInput(std::string(e.what()) + " (colour image " + frame.color_path + ")");
  }
}

// The extraction thread of the real-time and live sources. It takes a frame from the mailbox only
// when the Track thread has taken the previous one from the handoff: the frame taken is then the
// newest, and a frame that cannot be processed in time is dropped in the mailbox. On an error,
// nobody downstream takes frames any more: `stop_upstream`, the mailbox stopped, the handoff
// finished with the exception.
void ExtractNewest(FrameProcessor& processor, Channel* mailbox, Channel* handoff,
                   const std::function<void()>& stop_upstream) {
  try {
    ReplayItem item;
    while (handoff->WaitForRoom(1) && mailbox->Pop(&item)) {
      if (item.kind == ReplayItem::Kind::kFrame) PrepareItem(processor, &item);
      handoff->Push(std::move(item));
    }
    handoff->Finish();
  } catch (...) {
    stop_upstream();
    mailbox->Stop();
    handoff->Finish(std::current_exception());
  }
}

class SequentialSource : public FrameSource {
 public:
  SequentialSource(SequenceReader& reader, FrameProcessor& processor, int max_positions, bool stop_on_corrupt)
      : reader_(reader), processor_(processor), max_positions_(max_positions), stop_on_corrupt_(stop_on_corrupt) {}

  bool Next(ReplayItem* item) override {
    if (done_ || position_ >= max_positions_) return false;
    *item = ReplayItem();
    if (!ReadPosition(reader_, position_, item)) {
      done_ = true;
      return false;
    }
    ++position_;
    if (item->kind == ReplayItem::Kind::kFrame) {
      item->arrival_ms = NowMs();
      PrepareItem(processor_, item);
    } else if (stop_on_corrupt_) {
      done_ = true;
    }
    return true;
  }

 private:
  SequenceReader& reader_;
  FrameProcessor& processor_;
  int max_positions_;
  bool stop_on_corrupt_;
  int position_ = 0;
  bool done_ = false;
};

// One thread reads and Prepares ahead of the Track thread, at most kQueuedFrames prepared frames
// ahead; its output is exactly the sequential one, only sooner.
class PipelinedSource : public FrameSource {
 public:
  static constexpr int kQueuedFrames = 2;

  PipelinedSource(SequenceReader& reader, FrameProcessor& processor, int max_positions, bool stop_on_corrupt)
      : reader_(reader),
        processor_(processor),
        max_positions_(max_positions),
        stop_on_corrupt_(stop_on_corrupt),
        worker_([this] { Produce(); }) {}

  ~PipelinedSource() override {
    queue_.Stop();
    worker_.join();
  }

  bool Next(ReplayItem* item) override { return queue_.Pop(item); }

 private:
  void Produce() {
    try {
      for (int position = 0; position < max_positions_; ++position) {
        if (!queue_.WaitForRoom(kQueuedFrames)) return;
        ReplayItem item;
        if (!ReadPosition(reader_, position, &item)) break;
        const bool stop = item.kind == ReplayItem::Kind::kCorrupt && stop_on_corrupt_;
        if (item.kind == ReplayItem::Kind::kFrame) {
          item.arrival_ms = NowMs();
          PrepareItem(processor_, &item);
        }
        queue_.Push(std::move(item));
        if (stop) break;
      }
      queue_.Finish();
    } catch (...) {
      queue_.Finish(std::current_exception());
    }
  }

  SequenceReader& reader_;
  FrameProcessor& processor_;
  int max_positions_;
  bool stop_on_corrupt_;
  Channel queue_;
  std::thread worker_;  // last: starts once everything it uses exists
};

// A live camera and the pipeline behind it, on four threads:
//   decoder     reads and decodes up to `read_ahead` frames ahead — a camera delivers decoded images,
//               so decoding must not delay arrivals (its CPU time is still spent on this machine);
//   clock       at each frame's arrival time puts it into the one-frame mailbox (PostLatest: a frame
//               still waiting there is dropped);
//   extraction  whenever the Track thread has taken the previous prepared frame, takes the newest
//               frame from the mailbox and Prepares it;
//   caller      Tracks (Next).
class RealtimeSource : public FrameSource {
 public:
  RealtimeSource(SequenceReader& reader, FrameProcessor& processor, int max_positions, const ReplayOptions& options)
      : reader_(reader),
        processor_(processor),
        max_positions_(max_positions),
        stop_on_corrupt_(options.stop_on_corrupt),
        speed_(options.realtime_speed),
        read_ahead_(options.realtime_read_ahead),
        decoder_nice_(options.realtime_decoder_nice),
        decoder_([this] { RunDecoder(); }),
        clock_thread_([this] { RunClock(); }),
        extraction_([this] { RunExtraction(); }) {}

  ~RealtimeSource() override {
    decoded_.Stop();
    mailbox_.Stop();
    handoff_.Stop();
    decoder_.join();
    clock_thread_.join();
    extraction_.join();
  }

  bool Next(ReplayItem* item) override { return handoff_.Pop(item); }
  int LateArrivals() const override { return late_arrivals_.load(); }
  double MaxLateMs() const override { return max_late_ms_.load(); }

 private:
  void RunDecoder() {
    std::string error;
    if (!LowerThreadPriority(decoder_nice_, &error)) {
      Logger("pipeline")->debug("realtime decoder thread: {} (it keeps the pipeline's priority)", error);
    }
    try {
      for (int position = 0; position < max_positions_; ++position) {
        if (!decoded_.WaitForRoom(read_ahead_)) return;
        ReplayItem item;
        if (!ReadPosition(reader_, position, &item)) break;
        const bool stop = item.kind == ReplayItem::Kind::kCorrupt && stop_on_corrupt_;
        decoded_.Push(std::move(item));
        if (stop) break;
      }
      decoded_.Finish();
    } catch (...) {
      decoded_.Finish(std::current_exception());
    }
  }

  void RunClock() {
    try {
      // The camera starts streaming once the read-ahead buffer is full (or the sequence is short).
      decoded_.WaitForFrames(read_ahead_);
      bool started = false;
      double t0_s = 0.0, start_ms = 0.0;
      Clock::time_point start;
      ReplayItem item;
      while (decoded_.Pop(&item)) {
        if (item.kind == ReplayItem::Kind::kCorrupt) {
          mailbox_.Push(std::move(item));  // nothing to deliver; the note keeps its place in order
          continue;
        }
        if (!started) {
          started = true;
          t0_s = item.timestamp_s;
          start = Clock::now();
          start_ms = NowMs();
        }
        // Clamped: a duration_cast of a double beyond the clock's range is undefined behaviour, and
        // stamps far apart or a tiny speed give such waits (a year is as good as forever here).
        const double wait_ms = std::clamp((item.timestamp_s - t0_s) * 1000.0 / speed_, 0.0, kMaxWaitMs);
        const double due_ms = start_ms + wait_ms;
        const Clock::time_point due =
            start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(wait_ms));
        const double late_ms = NowMs() - due_ms;
        if (late_ms > kLateToleranceMs) {
          // The decoder fell behind (the replay machine, not the pipeline): the frame arrives now.
          // Atomic: an interrupted replay reads them while this thread still runs (found by TSan).
          ++late_arrivals_;
          max_late_ms_.store(std::max(max_late_ms_.load(), late_ms));
          item.arrival_ms = NowMs();
        } else {
          if (late_ms < 0.0 && !mailbox_.SleepUntil(due)) return;
          item.arrival_ms = due_ms;
        }
        mailbox_.PostLatest(std::move(item));
      }
      mailbox_.Finish();
    } catch (...) {
      mailbox_.Finish(std::current_exception());
    }
  }

  void RunExtraction() {
    ExtractNewest(processor_, &mailbox_, &handoff_, [this] { decoded_.Stop(); });  // the camera stops
  }

  SequenceReader& reader_;
  FrameProcessor& processor_;
  int max_positions_;
  bool stop_on_corrupt_;
  double speed_;
  static constexpr double kLateToleranceMs = 1.0;                 // scheduling slack, and the first frame's "due = now"
  static constexpr double kMaxWaitMs = 365.0 * 24 * 3600 * 1000;  // a year: beyond, a wait is a clamp
  int read_ahead_;
  int decoder_nice_;
  std::atomic<int> late_arrivals_{0};  // written by the clock thread only
  std::atomic<double> max_late_ms_{0.0};
  Channel decoded_;
  Channel mailbox_;
  Channel handoff_;
  std::thread decoder_;  // threads last: they start once everything they use exists
  std::thread clock_thread_;
  std::thread extraction_;
};

// Frames from a live driver: the clock is the driver's, the rest is the real-time source's back half.
class PushedSource : public PushedFrameSource {
 public:
  PushedSource(FrameProcessor& processor, bool latest_only, int queue_frames)
      : processor_(processor),
        latest_only_(latest_only),
        queue_frames_(queue_frames),
        extraction_([this] { RunExtraction(); }) {}

  ~PushedSource() override {
    mailbox_.Stop();
    handoff_.Stop();
    extraction_.join();
  }

  bool Push(RgbdFrame frame, int position) override {
    ReplayItem item;
    item.kind = ReplayItem::Kind::kFrame;
    item.position = position;
    item.timestamp_s = frame.timestamp_s;
    item.arrival_ms = NowMs();
    item.prepared.frame = std::move(frame);
    const std::lock_guard<std::mutex> lock(push_mu_);  // one producer at a time keeps positions in order
    if (finished_ || mailbox_.Stopped()) return false;
    if (latest_only_) {
      mailbox_.PostLatest(std::move(item));
    } else {
      if (!mailbox_.WaitForRoom(queue_frames_)) return false;
      mailbox_.Push(std::move(item));
    }
    return true;
  }

  void Finish() override {
    const std::lock_guard<std::mutex> lock(push_mu_);
    if (finished_) return;
    finished_ = true;
    mailbox_.Finish();
  }

  bool Next(ReplayItem* item) override { return handoff_.Pop(item); }

 private:
  void RunExtraction() {
    ExtractNewest(processor_, &mailbox_, &handoff_, [] {});  // pushes fail from now on (mailbox stopped)
  }

  FrameProcessor& processor_;
  bool latest_only_;
  int queue_frames_;
  std::mutex push_mu_;
  bool finished_ = false;
  Channel mailbox_;
  Channel handoff_;
  std::thread extraction_;  // last: starts once everything it uses exists
};

}  // namespace

std::unique_ptr<PushedFrameSource> MakePushedFrameSource(FrameProcessor& processor, bool latest_only,
                                                         int queue_frames) {
  return std::make_unique<PushedSource>(processor, latest_only, queue_frames);
}

std::unique_ptr<FrameSource> MakeFrameSource(const ReplayOptions& options, SequenceReader& reader,
                                             FrameProcessor& processor, int max_positions) {
  switch (options.mode) {
    case ReplayMode::kPipelined:
      return std::make_unique<PipelinedSource>(reader, processor, max_positions, options.stop_on_corrupt);
    case ReplayMode::kRealtime:
      // A live camera's first frames must not pay for the extractor's first-use allocations.
      processor.WarmUp();
      return std::make_unique<RealtimeSource>(reader, processor, max_positions, options);
    case ReplayMode::kSequential:
      break;
  }
  return std::make_unique<SequentialSource>(reader, processor, max_positions, options.stop_on_corrupt);
}

}  // namespace mmvo
