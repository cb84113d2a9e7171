#include "mmvo/features/extractor.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <numeric>
#include <opencv2/core/utility.hpp>
#include <set>

#include "core/job_pool.h"
#include "features/job_schedule.h"
#include "features/orientation.h"
#include "mmvo/core/error.h"
#include "mmvo/core/options.h"
#include "mmvo/core/timing.h"

namespace mmvo {
namespace {

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s.empty() ? "none" : s;
}

// Every name must be registered and appear once; `key` is the option's path for the message.
void CheckNames(const std::vector<std::string>& names, const std::vector<std::string>& registered, const char* key,
                const char* kind) {
  std::set<std::string> seen;
  for (const auto& name : names) {
    if (std::find(registered.begin(), registered.end(), name) == registered.end()) {
      throw ConfigError(std::string("features.") + key + ": unknown " + kind + " '" + name +
                        "' (registered: " + Join(registered) + ")");
    }
    if (!seen.insert(name).second) {
      throw ConfigError(std::string("features.") + key + ": " + kind + " '" + name + "' listed twice");
    }
  }
}

// Runs fn(i) for i in [0, n), handed out in the order `order` (a permutation of [0, n)): with a
// `pool` of more than one thread, each of its threads takes the next job of `order` until none is
// left, so a thread that finishes early takes the next job. OpenCV's parallel loops inside the
// detectors then run serially on whichever thread runs them (JobPool::Run), so the detectors never
// oversubscribe the cores. Before the pool, the jobs were the stripes of a cv::parallel_for_,
// whose TBB worker joined 3-4 ms late after a frame period idle (job_pool.h). Every index runs
// exactly once; the first exception (by index) is rethrown after all have finished.
template <class Fn>
void ForEachStage(const std::vector<size_t>& order, internal::JobPool* pool, Fn fn) {
  const size_t n = order.size();
  std::vector<std::exception_ptr> errors(n);
  auto run = [&](size_t i) {
    try {
      fn(i);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  if (pool && pool->Threads() > 1 && n > 1) {
    pool->Run(n, [&](size_t k) { run(order[k]); });
  } else {
    for (size_t i : order) run(i);
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

double SumMs(const std::map<std::string, double>& times) {
  double sum = 0.0;
  for (const auto& [stage, ms] : times) sum += ms;
  return sum;
}

std::string DescribeImage(const cv::Mat& m) {
  if (m.empty()) return "an empty image";
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " image of type " + cv::typeToString(m.type());
}

}  // namespace

void FeatureOptions::Visit(OptionVisitor& v) {
  v.Field("detectors", &detectors, "point detectors, run in this order");
  v.Field("descriptor", &descriptor, "descriptor of all point features", RegisteredDescriptors());
  v.Field("line_detectors", &line_detectors, "line segment detectors");
  v.Field("line_descriptor", &line_descriptor, "descriptor of line segments (if any line detector)");
  v.Nested("orb", &orb);
  v.Nested("gftt", &gftt);
  v.Nested("censure", &censure);
  v.Nested("grid", &grid);
  v.Nested("lsd", &lsd);
  v.Nested("lbd", &lbd);
  v.Field("parallel", &parallel,
          "run the detector chains, and the matching of their sets, concurrently (the extractor's and the "
          "tracker's own threads)");
}

void FeatureOptions::Validate() const {
  FeatureOptions copy = *this;
  CheckRanges(VisitOf(&copy), "features");
  if (detectors.empty()) {
    throw ConfigError(
        "features.detectors: at least one point detector is needed (registered: " + Join(RegisteredDetectors()) + ")");
  }
  CheckNames(detectors, RegisteredDetectors(), "detectors", "detector");
  CheckNames({descriptor}, RegisteredDescriptors(), "descriptor", "descriptor");
  CheckNames(line_detectors, RegisteredLineDetectors(), "line_detectors", "line detector");
  if (!line_detectors.empty()) {
    CheckNames({line_descriptor}, RegisteredLineDescriptors(), "line_descriptor", "line descriptor");
  }
  lsd.Validate();
  lbd.Validate();
}

FeatureExtractor::FeatureExtractor(const FeatureOptions& options) : options_(options) {
  options_.Validate();
  for (const auto& name : options_.detectors) detectors_.push_back(CreateDetector(name, options_));
  descriptor_ = CreateDescriptor(options_.descriptor, options_);
  for (const auto& name : options_.line_detectors) {
    line_detectors_.push_back(CreateLineDetector(name, options_));
  }
  if (!line_detectors_.empty()) line_descriptor_ = CreateLineDescriptor(options_.line_descriptor, options_);
}

FeatureExtractor::~FeatureExtractor() = default;

FrameFeatures FeatureExtractor::Extract(const cv::Mat& gray, std::map<std::string, double>* stage_ms,
                                        KeypointSizer* sizer, const ExtractionPlan* plan) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw InvalidInput("FeatureExtractor::Extract: expected a non-empty CV_8UC1 image, got " + DescribeImage(gray));
  }
  if (plan && ((!plan->run_points.empty() && plan->run_points.size() != detectors_.size()) ||
               (!plan->run_lines.empty() && plan->run_lines.size() != line_detectors_.size()) ||
               !(plan->feature_scale > 0.0 && plan->feature_scale <= 1.0))) {
    throw InvalidInput(
        "FeatureExtractor::Extract: the extraction plan does not match the configured detectors "
        "(or its feature_scale is outside (0, 1])");
  }
  const Stopwatch total;
  std::map<std::string, double> times;
  FrameFeatures frame;
  // The pyramid is built by the first stage that reads a level above 0 (oFAST's job, beside the
  // other detectors); "images" is its time, which is also inside that stage's own time.
  const FrameImages images(gray, options_.orb.scale_factor, options_.orb.levels);
  // Every set is named, whether or not the plan runs its detector (sets keep configuration order).
  frame.points.resize(detectors_.size());
  for (size_t i = 0; i < detectors_.size(); ++i) frame.points[i].detector = detectors_[i]->Name();
  frame.lines.resize(line_detectors_.size());
  bool any_lines = false;
  for (size_t i = 0; i < line_detectors_.size(); ++i) {
    frame.lines[i].detector = line_detectors_[i]->Name();
    any_lines = any_lines || !plan || plan->RunsLine(i);
  }
  // The line detectors (one after the other, one descriptor instance) are one more job beside the
  // point detectors': they read only the grey image.
  std::function<void(std::map<std::string, double>*)> lines_job;
  if (any_lines) lines_job = [&](std::map<std::string, double>* t) { ExtractLines(gray, plan, &frame.lines, t); };
  RunPointStages(images, sizer, plan, lines_job, &frame.points, &times);
  times["images"] = images.PyramidMs();
  times["extraction"] = total.ElapsedMs();
  if (stage_ms) {
    for (const auto& [stage, ms] : times) (*stage_ms)[stage] = ms;
  }
  return frame;
}

void FeatureExtractor::ExtractLines(const cv::Mat& gray, const ExtractionPlan* plan, std::vector<LineFeatures>* out,
                                    std::map<std::string, double>* times) {
  for (size_t i = 0; i < line_detectors_.size(); ++i) {
    const auto& detector = line_detectors_[i];
    if (plan && !plan->RunsLine(i)) continue;
    LineFeatures& lines = (*out)[i];
    Stopwatch watch;
    detector->Detect(gray, &lines);
    (*times)["detect." + lines.detector] += watch.ElapsedMs();
    watch.Restart();
    line_descriptor_->Compute(gray, &lines);
    (*times)["describe." + line_descriptor_->Name()] += watch.ElapsedMs();
  }
}

void FeatureExtractor::RunPointStages(const FrameImages& images, KeypointSizer* sizer, const ExtractionPlan* plan,
                                      const std::function<void(std::map<std::string, double>*)>& extra_job,
                                      std::vector<PointFeatures>* points, std::map<std::string, double>* times) {
  // One more slot for the extra job's times.
  std::vector<std::map<std::string, double>> stage_times(detectors_.size() + 1);
  std::map<std::string, double>& extra_times = stage_times.back();
  // The detectors this frame runs (all without a plan), in configuration order.
  std::vector<size_t> run;
  for (size_t i = 0; i < detectors_.size(); ++i) {
    if (!plan || plan->RunsPoint(i)) run.push_back(i);
  }
  const auto budget = [&](size_t i) {
    const int configured = detectors_[i]->MaxFeatures();
    if (!plan || plan->feature_scale >= 1.0) return configured;
    return std::max(1, static_cast<int>(std::lround(plan->feature_scale * configured)));
  };
  // Detection of every set, and the extra job beside it; with a sizer, the sizes once every set is
  // detected; then one description of all sets together (rBRIEF smooths each level once for all of
  // them). The sizes and the description (the tail) run on the thread that finishes the last
  // detector, while the extra job may still run on the other. Job 0 is the extra job (if any), the
  // others are the detectors run[]; they are handed out in the order that finishes soonest for
  // the times the jobs took in the frames before (job_ms_, moving averages). The order only
  // decides which thread computes what: each job writes its own output.
  job_ms_.resize(detectors_.size() + 2, 0.0);  // the detectors, the extra job, the tail
  const size_t first_point = extra_job ? 1 : 0;
  std::vector<double> expected;
  std::vector<char> is_point;
  if (extra_job) {
    expected.push_back(job_ms_[detectors_.size()]);
    is_point.push_back(0);
  }
  for (size_t i : run) {
    expected.push_back(job_ms_[i]);
    is_point.push_back(1);
  }
  const bool parallel = options_.parallel && expected.size() > 1;
  if (parallel && !pool_) {
    // One thread per core, at most one per job (every detector and the line job). Independent of
    // OpenCV's own pool (cv::setNumThreads, --opencv-threads), whose loops run serially inside.
    const int jobs = static_cast<int>(detectors_.size()) + (line_detectors_.empty() ? 0 : 1);
    pool_ = std::make_unique<internal::JobPool>(internal::JobPool::ThreadsFor(jobs));
  }
  std::vector<size_t> order(expected.size());
  std::iota(order.begin(), order.end(), size_t{0});
  if (parallel) order = internal::ShortestOrder(expected, is_point, job_ms_.back(), pool_->Threads());
  double tail_ms = 0.0;
  const auto tail = [&] {
    const Stopwatch watch;
    if (sizer) {
      const Stopwatch sizes_watch;
      sizer->AssignSizes(images, points);
      // Keypoints moved to another pyramid level are re-oriented there (the sizer clears their angle).
      for (auto& set : *points)
        internal::AssignIntensityCentroidAngles(images, options_.orb.patch_size / 2, &set.keypoints);
      (*times)["sizes"] = sizes_watch.ElapsedMs();
    }
    if (!run.empty()) DescribePoints(run, images, points, times);
    tail_ms = watch.ElapsedMs();
  };
  std::atomic<size_t> points_left{run.size()};
  std::atomic<bool> point_failed{false};
  // Called once per point job, after it: the last one runs the tail (unless a detector failed).
  const auto point_done = [&](bool ok) {
    if (!ok) point_failed = true;
    if (points_left.fetch_sub(1) == 1 && !point_failed) tail();
  };
  ForEachStage(order, parallel ? pool_.get() : nullptr, [&](size_t k) {
    if (k < first_point) return extra_job(&extra_times);
    const size_t i = run[k - first_point];
    try {
      DetectPoints(i, budget(i), images, &(*points)[i], &stage_times[i]);
    } catch (...) {
      point_done(false);
      throw;
    }
    point_done(true);
  });
  if (run.empty()) tail();  // the sizer still runs (no set to describe)
  constexpr double kNewWeight = 0.25;
  const auto update = [&](double* average, double ms) { *average += kNewWeight * (ms - *average); };
  if (extra_job) update(&job_ms_[detectors_.size()], SumMs(extra_times));
  for (size_t i : run) update(&job_ms_[i], SumMs(stage_times[i]));
  update(&job_ms_.back(), tail_ms);
  for (const auto& t : stage_times) {
    for (const auto& [stage, ms] : t) (*times)[stage] += ms;
  }
}

void FeatureExtractor::DetectPoints(size_t i, int budget, const FrameImages& images, PointFeatures* out,
                                    std::map<std::string, double>* times) {
  FeatureDetector& detector = *detectors_[i];
  out->detector = detector.Name();
  const Stopwatch watch;
  const GridOptions& grid = options_.grid;
  const int candidates = grid.enabled ? static_cast<int>(std::ceil(grid.candidate_factor * budget)) : budget;
  detector.Detect(images, candidates, &out->keypoints);
  if (grid.enabled) {
    SelectOnGrid(images.size(), budget, grid, &out->keypoints);
  } else if (static_cast<int>(out->keypoints.size()) > budget) {
    out->keypoints.resize(budget);  // detectors return their strongest first
  }
  internal::AssignIntensityCentroidAngles(images, options_.orb.patch_size / 2, &out->keypoints);
  (*times)["detect." + out->detector] += watch.ElapsedMs();
}

void FeatureExtractor::DescribePoints(const std::vector<size_t>& run, const FrameImages& images,
                                      std::vector<PointFeatures>* points, std::map<std::string, double>* times) {
  const Stopwatch watch;
  std::vector<std::vector<cv::KeyPoint>*> sets;
  std::vector<cv::Mat*> outputs;
  std::vector<size_t> before;
  for (size_t i : run) {
    PointFeatures* out = &(*points)[i];
    if (!out->size_fallback.empty()) {
      // rBRIEF drops keypoints too close to their level's border; drop them here with their flags.
      // cv::ORB rounds level coordinates on the far side (measured: y = 258.9 dropped in a 278-row
      // level with border 19), hence one pixel more than edge_threshold.
      size_t kept = 0;
      for (size_t k = 0; k < out->keypoints.size(); ++k) {
        if (!images.InsideLevel(out->keypoints[k].pt, out->keypoints[k].octave, options_.orb.edge_threshold + 1))
          continue;
        out->keypoints[kept] = out->keypoints[k];
        out->size_fallback[kept++] = out->size_fallback[k];
      }
      out->keypoints.resize(kept);
      out->size_fallback.resize(kept);
    }
    sets.push_back(&out->keypoints);
    outputs.push_back(&out->descriptors);
    before.push_back(out->keypoints.size());
  }
  descriptor_->ComputeSets(images, sets, outputs);
  for (size_t k = 0; k < run.size(); ++k) {
    const PointFeatures& out = (*points)[run[k]];
    if (!out.size_fallback.empty() && out.keypoints.size() != before[k]) {
      // The descriptor dropped keypoints it could not describe; the per-keypoint flags no longer line up.
      throw InvalidInput("FeatureExtractor: descriptor '" + descriptor_->Name() + "' dropped keypoints of '" +
                         out.detector + "' whose sizes were assigned (the sizer must keep octaves describable)");
    }
  }
  (*times)["describe." + descriptor_->Name()] += watch.ElapsedMs();
}

}  // namespace mmvo
