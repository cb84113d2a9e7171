// Internal: the front half of a replay — reading and feature extraction (FrameProcessor::Prepare) — for
// each ReplayMode, delivering the frames to the Track thread (the caller of Next) in sequence
// order. The modes are described in mmvo/pipeline/replay.h.
//
// Thread-safety: Next() is called from one thread only. The destructor stops and joins the
// source's threads, wherever they are (reading, extracting, waiting for an arrival time).
#pragma once

#include <memory>
#include <string>

#include "mmvo/core/timing.h"
#include "mmvo/io/sequence.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/tracking/frame_processor.h"

namespace mmvo {

// One position of the sequence as the Track thread sees it.
struct ReplayItem {
  enum class Kind {
    kFrame,    // `prepared` is ready for Tracker::Track
    kCorrupt,  // the reader could not read it; `error` says why
    kDropped,  // realtime: a newer frame arrived before extraction took this one
  };
  Kind kind = Kind::kFrame;
  int position = 0;  // 0-based position in the sequence (frames visited before it)
  double timestamp_s = 0.0;
  std::string error;
  PreparedFrame prepared;
  double arrival_ms = 0.0;  // on the source's clock (FrameSource::NowMs)
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next position in sequence order; false after the last one (or after a corrupt frame when
  // stopping on corrupt frames). An error of a reading or extraction thread is rethrown here, after
  // every item that precedes it.
  virtual bool Next(ReplayItem* item) = 0;
  // Frames whose decode ended after their scheduled arrival (realtime only; the replay machine, not
  // the pipeline, was too slow), and the worst such delay.
  virtual int LateArrivals() const { return 0; }
  virtual double MaxLateMs() const { return 0.0; }
  double NowMs() const { return clock_.ElapsedMs(); }

 protected:
  Stopwatch clock_;
};

// Frames pushed from outside (a live driver): `latest_only` keeps one waiting frame (a newer one
// replaces it; the old becomes a kDropped note), else up to `queue_frames` wait and Push blocks.
// An extraction thread Prepares them ahead of Next, like the real-time source. Push and Finish
// may be called from any thread; Next from one.
class PushedFrameSource : public FrameSource {
 public:
  virtual bool Push(RgbdFrame frame, int position) = 0;  // false once finished or stopped
  virtual void Finish() = 0;                             // no more frames
};
std::unique_ptr<PushedFrameSource> MakePushedFrameSource(FrameProcessor& processor, bool latest_only, int queue_frames);

// Reads at most `max_positions` positions of `reader` and Prepares their frames with `processor`
// (whose Process the caller runs). With stop_on_corrupt the source ends after the first corrupt frame.
std::unique_ptr<FrameSource> MakeFrameSource(const ReplayOptions& options, SequenceReader& reader,
                                             FrameProcessor& processor, int max_positions);

}  // namespace mmvo
