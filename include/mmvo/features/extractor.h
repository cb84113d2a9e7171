// Landmark extraction (SPEC §3): runs the configured point detectors (and, once registered, line
// detectors) on a frame and describes every detection.
//
//   features:
//     detectors: [orb]       # point detectors, run in this order
//     descriptor: rbrief     # one descriptor for all point features
//     line_detectors: []     # [lsd] turns lines on (line_options.h)
//     line_descriptor: lbd   # used only when line_detectors is not empty
//     orb: {max_features: 500, scale_factor: 1.2, levels: 8, ...}
//     gftt: {max_features: 500, ...}
//     censure: {max_features: 500, ...}
//     grid: {enabled: true, columns: 64, rows: 48, ...}   # grid.h
//     lsd: {variant: grow, max_lines: 150, ...}   # line_options.h
//     lbd: {variant: bands, ...}
//     parallel: true         # run the detector chains concurrently (the extractor's own threads), and
//                            # the tracker matches the sets concurrently
//
// Each detector's options live in their own section, read by the detector's factory.
//
// Per frame: the FrameImages (grey image and ORB's pyramid, built once, by the first stage that
// needs it, and shared by all point stages); then per point detector, in configuration order, Detect(candidate_factor x
// budget candidates when the grid is on) -> grid selection down to the budget (grid.h) -> intensity- centroid
// orientation of the keypoints without one; then one description of all point sets (DescriptorExtractor::ComputeSets:
// rBRIEF smooths each pyramid level once for every detector and describes the levels concurrently). With `parallel`,
// the detector chains (and the line detectors with their descriptor, as one more chain) run concurrently on the
// extractor's own threads (one per core, 2 here, at most one per chain, whatever cv::setNumThreads says; OpenCV's loops
// inside the chains run serially), started in the order that finishes soonest for their times in the frames before; the
// results do not depend on the thread that computed them or on the order.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mmvo/core/options.h"
#include "mmvo/features/censure_options.h"
#include "mmvo/features/descriptor.h"
#include "mmvo/features/detector.h"
#include "mmvo/features/gftt_options.h"
#include "mmvo/features/grid.h"
#include "mmvo/features/line_detector.h"
#include "mmvo/features/line_options.h"
#include "mmvo/features/orb_options.h"
#include "mmvo/features/types.h"

namespace mmvo {
namespace internal {
class JobPool;  // features/job_pool.h
}

// The `features:` section of the pipeline YAML.
struct FeatureOptions {
  std::vector<std::string> detectors{"orb"};  // names from the detector registry, distinct
  std::string descriptor = "rbrief";          // name from the descriptor registry
  std::vector<std::string> line_detectors;    // names from the line detector registry, distinct
  std::string line_descriptor = "lbd";        // line descriptor registry name (if lines are on)
  OrbOptions orb;                             // section `orb:`
  GfttOptions gftt;                           // section `gftt:`
  CensureOptions censure;                     // section `censure:`
  GridOptions grid;                           // section `grid:`, applied to every point detector
  LsdOptions lsd;                             // section `lsd:` (line_options.h)
  LbdOptions lbd;                             // section `lbd:` (line_options.h)
  bool parallel = true;                       // point detectors (and the tracker's matching) concurrently

  void Visit(OptionVisitor& v);
  // Ranges, plus: at least one point detector, no duplicates, every name registered (the
  // ConfigError lists the registered names).
  void Validate() const;
};

// A step between detection and description over all point sets of a frame: FEF²'s GFTT size
// approximation plugs in here (features does not depend on fef2). It may change keypoints' size and
// octave (the octave picks the pyramid level rBRIEF samples, so it must satisfy
// FrameImages::InsideLevel with orb.edge_threshold) and fill PointFeatures::size_fallback; it must
// not add, remove or move keypoints.
class KeypointSizer {
 public:
  virtual ~KeypointSizer() = default;
  virtual void AssignSizes(const FrameImages& images, std::vector<PointFeatures>* points) = 0;
};

// Which stages one Extract() call runs: the time budget's choice per frame (tracking/budget.h).
// A point or line detector that does not run leaves its set in FrameFeatures empty (its name set),
// so that sets keep their configuration order. Empty vectors mean "all" / "as configured".
struct ExtractionPlan {
  std::vector<bool> run_points;  // per features.detectors entry
  std::vector<bool> run_lines;   // per features.line_detectors entry
  double feature_scale = 1.0;    // (0, 1]: each point detector keeps this fraction of its max_features

  bool RunsPoint(size_t i) const { return run_points.empty() || run_points[i]; }
  bool RunsLine(size_t i) const { return run_lines.empty() || run_lines[i]; }
};

// Thread safety: Extract() is not re-entrant on one instance (the stages keep scratch state);
// use one extractor per thread. Distinct instances are independent.
class FeatureExtractor {
 public:
  explicit FeatureExtractor(const FeatureOptions& options);  // validates, creates the stages
  ~FeatureExtractor();

  // gray: CV_8UC1, non-empty, else InvalidInput. When `stage_ms` is given, sets (overwriting,
  // other keys untouched) per-stage times [ms]: "images" (the pyramid, built inside the first
  // stage that reads a level above 0, so also part of that stage's time; 0 when no stage needs
  // it), "detect.<detector>" (detection,
  // grid selection and orientation), "describe.<descriptor>" (one call for all point sets, after
  // all detection) and "extraction" (the wall time of the whole call). With `parallel`, the detect
  // times are each thread's own, so they may add up to more than "extraction". With a `sizer`, it
  // runs between detection and description ("sizes" in stage_ms). With a `plan`, only its stages
  // run, with its feature counts (sizes must match the configured detectors, else InvalidInput);
  // stages that do not run get no stage_ms entry.
  FrameFeatures Extract(const cv::Mat& gray, std::map<std::string, double>* stage_ms = nullptr,
                        KeypointSizer* sizer = nullptr, const ExtractionPlan* plan = nullptr);

  const FeatureOptions& options() const { return options_; }

 private:
  FeatureOptions options_;
  std::vector<std::unique_ptr<FeatureDetector>> detectors_;
  std::unique_ptr<DescriptorExtractor> descriptor_;  // describes every point set

  // All point detectors (in parallel if configured); PointFeatures in configuration order.
  // `extra_job` (if any) runs as one more concurrent stage beside the detection.
  void RunPointStages(const FrameImages& images, KeypointSizer* sizer, const ExtractionPlan* plan,
                      const std::function<void(std::map<std::string, double>*)>& extra_job,
                      std::vector<PointFeatures>* points, std::map<std::string, double>* times);
  // The line detectors and their descriptor, in configuration order (those the plan runs).
  void ExtractLines(const cv::Mat& gray, const ExtractionPlan* plan, std::vector<LineFeatures>* out,
                    std::map<std::string, double>* times);
  // Detect (up to `budget` keypoints), select and orient with detector i; adds its time to *times.
  void DetectPoints(size_t i, int budget, const FrameImages& images, PointFeatures* out,
                    std::map<std::string, double>* times);
  // Describes the point sets `run` (indices into *points) in one call; adds its time to *times.
  void DescribePoints(const std::vector<size_t>& run, const FrameImages& images, std::vector<PointFeatures>* points,
                      std::map<std::string, double>* times);
  std::vector<std::unique_ptr<LineDetector>> line_detectors_;
  std::unique_ptr<LineDescriptorExtractor> line_descriptor_;
  // Moving average of each concurrent job's time [ms]: the point detectors, then the line job.
  // It orders the jobs (longest first); it never changes what they compute.
  std::vector<double> job_ms_;
  // The threads of the concurrent jobs, created by the first parallel extraction.
  std::unique_ptr<internal::JobPool> pool_;
};

}  // namespace mmvo
