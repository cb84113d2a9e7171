#include "pipeline/frame_loop.h"

#include <spdlog/spdlog.h>

#include "mmvo/core/logging.h"
#include "mmvo/core/timing.h"
#include "pipeline/depth_check.h"

namespace mmvo {

void CountFrame(const FrameResult& r, ReplaySummary* s, bool keep_samples) {
  ++s->frames;
  switch (r.state) {
    case TrackingState::kTracking:
      ++s->tracked_frames;
      break;
    case TrackingState::kPredicted:
      ++s->predicted_frames;
      break;
    case TrackingState::kLost:
      ++s->lost_frames;
      break;
  }
  if (r.loss_event) ++s->lost_events;
  if (r.new_origin) ++s->origins;
  if (r.reloc_attempted) ++s->reloc_attempts;
  if (r.relocalised) ++s->relocalisations;
  if (r.link) s->links.push_back(*r.link);
  s->reloc_database_keyframes = r.reloc_database_keyframes;
  s->reloc_database_mb = r.reloc_database_mb;
  if (r.map_anchor_keyframe >= 0) ++s->map_anchors;
  if (r.new_keyframe_index >= 0) ++s->keyframes;
  if (r.imu_prior) ++s->imu_prior_frames;
  for (const std::string& stage : r.stages_run) ++s->stage_runs[stage];
  if (r.budget_ms > 0.0) {
    ++s->budget_frames;
    s->budget_ms_sum += r.budget_ms;
    s->feature_scale_sum += r.feature_scale;
  }
  if (!keep_samples) return;
  for (const auto& kv : r.stage_ms) s->timings.Add(kv.first, kv.second);
  if (r.stage_ms.count("map") && r.HasPose() && !r.new_origin) s->map_matches.push_back(r.num_map_matches);
  if (r.ba_applied) {
    s->ba.Add("ba_solve", r.ba_solve_ms);
    s->ba_cpu_ms += r.ba_cpu_ms;
  }
}

LoopEnd RunFrameLoop(FrameSource& source, FrameProcessor& processor, bool stop_on_corrupt,
                     const std::atomic<bool>* stop, const FrameLoopHooks& hooks, ReplaySummary* summary,
                     std::string* error) {
  auto log = Logger("replay");
  ReplayItem item;
  DepthCheck depth;
  // Whatever ends the loop, the summary says what the depth images held.
  struct DepthInto {
    const DepthCheck& check;
    ReplaySummary* summary;
    ~DepthInto() {
      summary->depth_frames = check.frames();
      summary->depth_valid_frames = check.valid_frames();
      summary->depth_problem = check.Problem();
    }
  } depth_into{depth, summary};
  while (source.Next(&item)) {
    if (stop != nullptr && stop->load()) {
      summary->interrupted = true;  // at a frame boundary: this frame is neither tracked nor written
      log->warn("interrupted: stopping after {} frames", summary->frames);
      return LoopEnd::kInterrupted;
    }
    if (item.kind == ReplayItem::Kind::kCorrupt) {
      ++summary->corrupt_frames;
      if (hooks.on_item) hooks.on_item(item, nullptr, *summary);
      if (stop_on_corrupt) {
        if (error) *error = item.error;
        return LoopEnd::kCorruptStop;
      }
      log->warn("skipping corrupt frame: {}", item.error);
    } else if (item.kind == ReplayItem::Kind::kDropped) {
      ++summary->dropped_frames;
      if (hooks.on_item) hooks.on_item(item, nullptr, *summary);
    } else {
      if (hooks.imu) hooks.imu(item.prepared.frame.timestamp_s, processor);
      depth.Add(item.prepared.frame);
      FrameResult r = processor.Process(std::move(item.prepared));
      // Arrival to pose; then the work the frame leaves for after it (a keyframe's map insertion).
      const double latency_ms = source.NowMs() - item.arrival_ms;
      if (hooks.on_pose) hooks.on_pose(item, r);
      processor.FinishFrame(&r);
      processor.ObserveLatency(latency_ms);
      if (hooks.keep_samples) summary->latency.Add("latency", latency_ms);
      CountFrame(r, summary, hooks.keep_samples);
      if (hooks.on_item) hooks.on_item(item, &r, *summary);
    }
  }
  return LoopEnd::kEnd;
}

}  // namespace mmvo
