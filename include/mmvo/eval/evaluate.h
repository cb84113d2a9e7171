// Whole-trajectory evaluation: association, ATE and RPE per coordinate origin, completeness.
//
// Each origin segment of the estimate is aligned to ground truth on its own (ATE) and RPE pairs
// never cross origins; the overall statistics are taken over the errors of all segments together.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mmvo/core/options.h"
#include "mmvo/core/pose.h"
#include "mmvo/eval/ate.h"
#include "mmvo/eval/completeness.h"
#include "mmvo/eval/estimate_file.h"
#include "mmvo/eval/rpe.h"

namespace mmvo {

struct EvalOptions {
  double max_diff_s = 0.02;            // association window estimate <-> ground truth <-> frames, s
  std::string rpe_delta = "1s";        // RPE interval: "<n>f" frames or "<x>s" seconds
  std::string rpe_convention = "evo";  // evo | tum-script (see rpe.h)
  std::string alignment = "se3";       // se3 | sim3 (Umeyama, per origin)
  int gt_header_lines = 0;             // lines skipped at the top of the ground truth (IndoorMCD: 2)

  void Visit(OptionVisitor& v);
  // Ranges and choices, and that rpe_delta parses; throws ConfigError naming the key.
  void Validate() const;
};

struct OriginEvaluation {
  int origin_id = 0;
  int poses = 0;                     // estimate poses of this origin
  int associated_poses = 0;          // of which have ground truth
  double completeness_share = -1.0;  // counted poses / frames with GT; < 0 without a sequence
  ErrorStats ate_m;
  double scale = 1.0;  // Sim(3) scale (1 for SE(3)); estimate -> ground truth
  bool scale_degenerate = false;
  ErrorStats rpe_trans_m;
  int rpe_pairs = 0;
};

struct EvaluationResult {
  EvalOptions options;
  int estimated_poses = 0;   // poses in the estimate
  int associated_poses = 0;  // poses with a ground-truth stamp within max_diff_s
  ErrorStats ate_m;          // over all origins
  RpeResult rpe;             // over all origins; pair indices refer to `associated`
  // Why the RPE has no pair (the delta is longer than every origin); "" when it has pairs. The ATE
  // is still a result: a short clip evaluated at the default 1 s gets its ATE.
  std::string rpe_missing;
  std::optional<CompletenessResult> completeness;  // only when a frame list was given
  std::vector<OriginEvaluation> origins;

  // Associated data, in estimate order, for plots: ground truth, aligned estimate, origin index.
  std::vector<Vec3> gt_positions;
  std::vector<Vec3> aligned_est_positions;
  std::vector<int> origin_index;  // index into `origins` per associated pose
};

// Evaluates `estimate` against `ground_truth`. `frame_stamps_s` (may be null) is the sequence's
// frame list for completeness. Throws InvalidInput when no pose associates or when no RPE pair fits
// (Δ longer than every origin segment), ConfigError for invalid options.
EvaluationResult EvaluateTrajectory(const Trajectory& ground_truth, const EstimateTrajectory& estimate,
                                    const EvalOptions& options, const std::vector<double>* frame_stamps_s = nullptr);

struct EvalFiles {
  std::string ground_truth;  // TUM trajectory (gt_header_lines skipped)
  std::string estimate;      // TUM trajectory, optionally with `# origin <id>` markers
  std::string frames;        // sequence folder or rgb list; empty: no completeness
};

// Reads the files and evaluates. Errors name the file (and line) they come from.
EvaluationResult EvaluateFiles(const EvalFiles& files, const EvalOptions& options);

}  // namespace mmvo
