#include "mmvo/map/window_ba.h"

#include <ceres/rotation.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "map/ba_solver.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/timing.h"

namespace mmvo {

namespace ba_internal {

void PoseToParameters(const Isometry3& T, double* params) {
  const Mat3 R = T.linear();
  // Column-major, as ceres::RotationMatrixToAngleAxis expects by default.
  ceres::RotationMatrixToAngleAxis(R.data(), params);
  for (int k = 0; k < 3; ++k) params[3 + k] = T.translation()(k);
}

Isometry3 ParametersToPose(const double* params) {
  Mat3 R;
  ceres::AngleAxisToRotationMatrix(params, R.data());
  Isometry3 T = Isometry3::Identity();
  T.linear() = Quat(R).normalized().toRotationMatrix();
  T.translation() = Vec3(params[3], params[4], params[5]);
  return T;
}

}  // namespace ba_internal

namespace {

using ba_internal::BaParameters;
using ba_internal::ParametersToPose;
using ba_internal::PoseToParameters;

// The squared residual norm of every observation at x, without loss [sigma²]; -1 where the
// landmark lies behind the keyframe.
std::vector<double> ObservationChi2s(const BaProblem& p, const MapBaOptions& o, const BaParameters& x) {
  std::map<int, ba_internal::PoseLinearisation> poses;
  for (const auto& [id, params] : x.poses) poses[id].Set(params.data(), false);
  std::vector<double> chi2(p.observations.size(), -1.0);
  for (size_t i = 0; i < p.observations.size(); ++i) {
    const BaObservation& obs = p.observations[i];
    const ba_internal::ObservationModel model = ba_internal::ModelOf(obs, p.focal_px, o.depth_bf_px_m);
    double r[3] = {0.0, 0.0, 0.0};
    if (ba_internal::EvaluateObservation(model, poses.at(obs.keyframe_id), x.points.at(obs.landmark_id).data(), r,
                                         nullptr, nullptr)) {
      chi2[i] = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    }
  }
  return chi2;
}

// Behind the camera, or beyond the chi² test of its kind.
bool IsOutlier(const MapBaOptions& o, const BaObservation& obs, double chi2) {
  return chi2 < 0.0 || chi2 > (obs.depth_m > 0.0 ? o.chi2_reprojection_depth : o.chi2_reprojection);
}

}  // namespace

namespace ba_internal {

std::unique_ptr<BaSolver> MakeBaSolver(const std::string& name, const BaProblem& problem, const MapBaOptions& options,
                                       const std::vector<char>& active, BaParameters* x,
                                       const std::atomic<bool>* cancel, ExtractionYield* yield) {
  if (name == "schur_lm") return MakeSchurLmSolver(problem, options, active, x, cancel, yield);
  if (name == "ceres") return MakeCeresSolver(problem, options, active, x, cancel, yield);
  throw ConfigError("tracker.map.ba.solver: unknown solver '" + name + "' (schur_lm, ceres)");
}

}  // namespace ba_internal

bool BaProblem::IsFixed(int keyframe_id) const { return std::binary_search(fixed.begin(), fixed.end(), keyframe_id); }

namespace {

// The solve; the problem and its cost objects end with this scope, inside the timed region.
void Solve(const MapBaOptions& o, const BaProblem& p, const std::atomic<bool>* cancel, const std::atomic<int>* hold,
           BaResult* out) {
  BaResult& result = *out;
  result.newest_keyframe = p.newest_keyframe;
  result.num_keyframes = static_cast<int>(p.T_origin_kf.size());
  result.num_fixed = static_cast<int>(p.fixed.size());
  result.num_observations = static_cast<int>(p.observations.size());
  BaParameters x;
  for (const auto& [id, T] : p.T_origin_kf) PoseToParameters(T.inverse(), x.poses[id].data());
  for (const auto& [id, pt] : p.landmarks) x.points[id] = {pt.x(), pt.y(), pt.z()};
  // Observations behind their camera at the start cannot be evaluated: outliers from the outset.
  std::vector<char> active(p.observations.size(), 1);
  int num_active = 0;
  const std::vector<double> start_chi2 = ObservationChi2s(p, o, x);
  for (size_t i = 0; i < p.observations.size(); ++i) {
    active[i] = start_chi2[i] >= 0.0 ? 1 : 0;
    num_active += active[i];
  }
  if (num_active == 0 || static_cast<int>(p.fixed.size()) >= static_cast<int>(p.T_origin_kf.size())) {
    result.failure = "nothing to optimise";
    return;
  }
  ba_internal::ExtractionYield yield(hold, o.extraction_yield_ms);
  const std::unique_ptr<ba_internal::BaSolver> solver =
      ba_internal::MakeBaSolver(o.solver, p, o, active, &x, cancel, &yield);  // ends with this scope
  const ba_internal::PassSummary first = solver->RunPass(o.first_pass_iterations);
  if (!first.ok) {
    result.failure = cancel && cancel->load() ? "cancelled" : "first pass: " + first.message;
    return;
  }
  result.initial_cost = first.initial_cost;
  result.final_cost = first.final_cost;
  result.iterations = first.iterations;
  int removed = 0;
  const std::vector<double> first_chi2 = ObservationChi2s(p, o, x);
  for (size_t i = 0; i < p.observations.size(); ++i) {
    if (!active[i] || !IsOutlier(o, p.observations[i], first_chi2[i])) continue;
    active[i] = 0;
    solver->Deactivate(i);
    ++removed;
  }
  // Without outliers the first pass has converged or used its iterations: the second continues it.
  if (o.second_pass_iterations > 0 && !(cancel && cancel->load()) && (removed > 0 || !first.converged)) {
    const ba_internal::PassSummary second = solver->RunPass(o.second_pass_iterations);
    if (!second.ok) {
      result.failure = cancel && cancel->load() ? "cancelled" : "second pass: " + second.message;
      return;
    }
    result.final_cost = second.final_cost;
    result.iterations += second.iterations;
  }
  if (cancel && cancel->load()) {
    result.failure = "cancelled";
    return;
  }
  const std::vector<double> final_chi2 = ObservationChi2s(p, o, x);
  for (size_t i = 0; i < p.observations.size(); ++i) {
    const BaObservation& obs = p.observations[i];
    if (!active[i] || IsOutlier(o, obs, final_chi2[i])) result.outliers.emplace_back(obs.landmark_id, obs.keyframe_id);
  }
  for (const auto& [id, params] : x.poses) {
    if (!p.IsFixed(id)) result.T_origin_kf[id] = ParametersToPose(params.data()).inverse();
  }
  for (const auto& [id, pt] : x.points) result.landmarks[id] = Vec3(pt[0], pt[1], pt[2]);
  result.success = true;
}

}  // namespace

BaResult SolveWindowBa(const MapBaOptions& o, const BaProblem& p, const std::atomic<bool>* cancel,
                       const std::atomic<int>* hold) {
  const Stopwatch sw;
  const double cpu_start = ThreadCpuMs();
  BaResult result;
  Solve(o, p, cancel, hold, &result);
  result.solve_ms = sw.ElapsedMs();
  result.cpu_ms = ThreadCpuMs() - cpu_start;
  return result;
}

}  // namespace mmvo
