// The local-map stage of the tracker: the map of the current origin, tracking frames against it
// and the window bundle adjustment on each new keyframe — inline, or on its own thread whose
// result is taken at a frame boundary (MapBaOptions::thread).
//
//   per frame:    TakeOptimisation()  (applies a finished BA; corrections for the tracker's poses)
//                 Track(input)        (after the frame -> keyframe estimate)
//   per keyframe: AddKeyframe(kf)     (inline BA runs here; a background BA starts here, or at the
//                                      next frame boundary once the running one has been taken)
//
// Thread-safety: all calls from the tracker's thread. The background thread only ever sees a
// copy of the window (BaProblem), so a frame never waits for it; Reset (new origin) discards a
// running solve's result without waiting for it.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/estimation/cme.h"
#include "mmvo/map/local_map.h"
#include "mmvo/map/map_options.h"
#include "mmvo/map/map_tracking.h"
#include "mmvo/map/window_ba.h"

namespace mmvo {

// A bundle adjustment result taken into the map.
struct MapOptimisationUpdate {
  bool applied = false;
  double solve_ms = 0.0;  // the solve's own time (on whichever thread)
  double cpu_ms = 0.0;    // ... and the CPU time it took there
  int iterations = 0;
  int outliers = 0;
  std::map<int, Isometry3> corrections;  // keyframe id -> T_new_old (origin frame), keyframes that moved
};

class LocalMapper {
 public:
  // `extracting`, when given: the number of frames being extracted right now (the tracker's); the
  // background solve waits while it is above 0, at its iteration boundaries and between its residual
  // evaluations (ba.extraction_yield_ms).
  // It must outlive the mapper.
  LocalMapper(const MapOptions& options, const CmeOptions& cme, const PyramidScale& pyramid,
              const PinholeCamera& camera, const std::atomic<int>* extracting = nullptr);
  ~LocalMapper();  // cancels and joins a running background solve
  LocalMapper(const LocalMapper&) = delete;
  LocalMapper& operator=(const LocalMapper&) = delete;

  // With `thread: auto`: whether BA runs in the background (live or pipelined feed) or inline.
  void SetBackground(bool background);

  void Reset();  // a new origin: an empty map
  MapOptimisationUpdate TakeOptimisation();
  // Waits for a running background solve and takes its result (end of a run).
  MapOptimisationUpdate Finish();

  // Tracks the frame against the map and updates the landmarks' quality record.
  bool Track(const MapTrackingInput& input, MapTrackingReport* report);
  // Inserts the keyframe, then the anchor verified against it (map reuse), if one is given, before
  // the bundle adjustment; returns the time spent in bundle adjustment inline [ms] (0 otherwise).
  double AddKeyframe(const NewKeyframe& keyframe, KeyframeInsertionReport* report,
                     const AnchorKeyframe* anchor = nullptr, AnchorInsertionReport* anchor_report = nullptr);

  // The map's current pose of a keyframe; false when it is not (or no longer) in the map.
  bool KeyframePose(int keyframe_id, Isometry3* T_origin_kf) const;
  const LocalMap& map() const { return map_; }
  bool SolveRunning() const;

 private:
  class Worker;
  MapOptimisationUpdate Apply(const BaResult& result);
  // The inline result, or the background one (waiting for it when `wait`), applied.
  MapOptimisationUpdate TakeResult(bool wait);
  void StartBackgroundSolve();

  MapOptions options_;
  CmeOptions cme_;
  PinholeCamera camera_;
  LocalMap map_;
  bool background_ = false;
  const std::atomic<int>* extracting_ = nullptr;  // see the constructor
  int generation_ = 0;                            // counts resets: a solve of an older map is not applied
  bool solve_wanted_ = false;                     // a keyframe arrived while a solve was running
  std::unique_ptr<BaResult> inline_result_;       // inline: solved in AddKeyframe, applied at the next boundary
  std::unique_ptr<Worker> worker_;
  LocalWindow window_;  // of window_reference_ at map revision window_revision_
  int window_reference_ = -1;
  long window_revision_ = -1;
};

}  // namespace mmvo
