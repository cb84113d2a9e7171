#include "mmvo/map/local_mapper.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "core/thread_priority.h"
#include "mmvo/core/logging.h"

namespace mmvo {

// One background solve at a time. A problem carries the map generation it was built in; results
// of an older generation (the map was reset meanwhile) are dropped.
class LocalMapper::Worker {
 public:
  Worker(const MapBaOptions& options, const std::atomic<int>* hold)
      : options_(options), hold_(hold), thread_([this] { Run(); }) {}
  ~Worker() {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cancel_ = true;
    cv_.notify_all();
    thread_.join();
  }

  bool Idle() {
    const std::lock_guard<std::mutex> lock(mu_);
    return !job_ && !running_ && !result_;
  }
  bool Running() {
    const std::lock_guard<std::mutex> lock(mu_);
    return job_ || running_;
  }
  void Submit(BaProblem problem, int generation) {
    {
      const std::lock_guard<std::mutex> lock(mu_);
      job_ = std::make_unique<BaProblem>(std::move(problem));
      job_generation_ = generation;
    }
    cv_.notify_all();
  }
  // Cancels a running solve: its result will not be wanted.
  void Cancel() {
    const std::lock_guard<std::mutex> lock(mu_);
    job_.reset();
    if (running_) cancel_ = true;
    result_.reset();
  }
  // A finished result, without waiting; `wait`: waits for a submitted or running solve first.
  std::unique_ptr<BaResult> Take(int generation, bool wait) {
    std::unique_lock<std::mutex> lock(mu_);
    if (wait) cv_.wait(lock, [&] { return !job_ && !running_; });
    if (!result_ || result_generation_ != generation) {
      result_.reset();
      return nullptr;
    }
    return std::move(result_);
  }

 private:
  void Run() {
    std::string error;
    if (!LowerThreadPriority(options_.thread_nice, &error)) {
      Logger("map")->debug("bundle adjustment thread: {} (it keeps the frame threads' priority)", error);
    }
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait(lock, [&] { return stop_ || job_; });
      if (stop_) return;
      std::unique_ptr<BaProblem> job = std::move(job_);
      const int generation = job_generation_;
      running_ = true;
      cancel_ = false;
      lock.unlock();
      auto result = std::make_unique<BaResult>(SolveWindowBa(options_, *job, &cancel_, hold_));
      lock.lock();
      running_ = false;
      if (!cancel_) {
        result_ = std::move(result);
        result_generation_ = generation;
      }
      cv_.notify_all();
    }
  }

  MapBaOptions options_;
  const std::atomic<int>* hold_;  // frames being extracted (the tracker's), or null
  std::mutex mu_;
  std::condition_variable cv_;
  std::unique_ptr<BaProblem> job_;
  int job_generation_ = 0;
  bool running_ = false;
  std::unique_ptr<BaResult> result_;
  int result_generation_ = 0;
  bool stop_ = false;
  std::atomic<bool> cancel_{false};
  std::thread thread_;  // last: starts once everything it uses exists
};

LocalMapper::LocalMapper(const MapOptions& options, const CmeOptions& cme, const PyramidScale& pyramid,
                         const PinholeCamera& camera, const std::atomic<int>* extracting)
    : options_(options),
      cme_(cme),
      camera_(camera),
      map_(options, camera, pyramid),
      background_(options.ba.thread == "background"),
      extracting_(extracting) {}

LocalMapper::~LocalMapper() = default;

void LocalMapper::SetBackground(bool background) {
  if (options_.ba.thread == "auto") background_ = background;
}

void LocalMapper::Reset() {
  map_.Clear();
  ++generation_;
  solve_wanted_ = false;
  inline_result_.reset();
  if (worker_) worker_->Cancel();
}

bool LocalMapper::SolveRunning() const { return worker_ && worker_->Running(); }

MapOptimisationUpdate LocalMapper::Apply(const BaResult& result) {
  MapOptimisationUpdate u;
  u.solve_ms = result.solve_ms;
  u.cpu_ms = result.cpu_ms;
  u.iterations = result.iterations;
  if (!result.success) {
    Logger("map")->debug("bundle adjustment up to keyframe {} not applied: {}", result.newest_keyframe, result.failure);
    return u;
  }
  u.applied = true;
  u.outliers = static_cast<int>(result.outliers.size());
  Logger("map")->debug(
      "bundle adjustment up to keyframe {}: {} keyframes ({} fixed), {} landmarks, {} observations, "
      "{} outliers, {} iterations, cost {:.1f} -> {:.1f}, {:.1f} ms",
      result.newest_keyframe, result.num_keyframes, result.num_fixed, result.landmarks.size(), result.num_observations,
      result.outliers.size(), result.iterations, result.initial_cost, result.final_cost, result.solve_ms);
  u.corrections = ApplyWindowResult(result, &map_);
  const auto newest = u.corrections.find(result.newest_keyframe);
  if (newest != u.corrections.end()) {
    Logger("map")->debug("bundle adjustment moved keyframe {} by {:.2f} mm, {:.3f} deg", result.newest_keyframe,
                         1000.0 * newest->second.translation().norm(), RadToDeg(RotationAngle(newest->second)));
  }
  return u;
}

void LocalMapper::StartBackgroundSolve() {
  if (!worker_) worker_ = std::make_unique<Worker>(options_.ba, extracting_);
  worker_->Submit(BuildWindowProblem(map_, camera_), generation_);
  solve_wanted_ = false;
}

MapOptimisationUpdate LocalMapper::TakeResult(bool wait) {
  MapOptimisationUpdate u;
  if (inline_result_) {
    u = Apply(*inline_result_);
    inline_result_.reset();
  } else if (worker_) {
    const std::unique_ptr<BaResult> result = worker_->Take(generation_, wait);
    if (result) u = Apply(*result);
  }
  return u;
}

MapOptimisationUpdate LocalMapper::TakeOptimisation() {
  MapOptimisationUpdate u = TakeResult(false);
  if (solve_wanted_ && worker_ && worker_->Idle()) StartBackgroundSolve();
  return u;
}

MapOptimisationUpdate LocalMapper::Finish() {
  MapOptimisationUpdate u = TakeResult(true);
  solve_wanted_ = false;
  return u;
}

bool LocalMapper::Track(const MapTrackingInput& input, MapTrackingReport* report) {
  // Frames between two keyframes share their window while the map does not change.
  if (window_reference_ != input.reference_keyframe || window_revision_ != map_.revision()) {
    window_ = map_.Window(input.reference_keyframe);
    window_reference_ = input.reference_keyframe;
    window_revision_ = map_.revision();
  }
  const bool ok = TrackLocalMap(map_, window_, input, camera_, cme_, report);
  map_.MarkVisible(report->in_view);
  if (ok) map_.MarkFound(report->inliers);
  return ok;
}

double LocalMapper::AddKeyframe(const NewKeyframe& keyframe, KeyframeInsertionReport* report,
                                const AnchorKeyframe* anchor, AnchorInsertionReport* anchor_report) {
  *report = map_.AddKeyframe(keyframe);
  if (anchor != nullptr) {
    const AnchorInsertionReport a = map_.AddAnchor(*anchor);
    if (anchor_report != nullptr) *anchor_report = a;
  }
  if (!options_.ba.enabled || map_.keyframes().size() < 2) return 0.0;
  if (!background_) {
    inline_result_ = std::make_unique<BaResult>(SolveWindowBa(options_.ba, BuildWindowProblem(map_, camera_)));
    return inline_result_->solve_ms;
  }
  // One solve at a time: a keyframe arriving while one runs asks for the next.
  if (!worker_ || worker_->Idle()) {
    StartBackgroundSolve();
  } else {
    solve_wanted_ = true;
  }
  return 0.0;
}

bool LocalMapper::KeyframePose(int keyframe_id, Isometry3* T_origin_kf) const {
  const MapKeyframe* kf = map_.FindKeyframe(keyframe_id);
  if (kf == nullptr) return false;
  *T_origin_kf = kf->T_origin_kf;
  return true;
}

}  // namespace mmvo
