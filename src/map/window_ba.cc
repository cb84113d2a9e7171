#include "mmvo/map/window_ba.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <memory>

#include "map/ba_residuals.h"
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

using ba_internal::ParametersToPose;
using ba_internal::PoseToParameters;

struct Parameters {
  std::map<int, std::array<double, 6>> poses;   // T_kf_origin
  std::map<int, std::array<double, 3>> points;  // p_origin
};

// Stops the solve when `cancel` is set (the tracker no longer wants the result).
class CancelCallback : public ceres::IterationCallback {
 public:
  explicit CancelCallback(const std::atomic<bool>* cancel) : cancel_(cancel) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return cancel_ && cancel_->load() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::atomic<bool>* cancel_;
};

// At each iteration boundary: waits while the tracker extracts a frame (ExtractionYield), then
// starts the next iteration's wait budget.
class HoldCallback : public ceres::IterationCallback {
 public:
  explicit HoldCallback(ba_internal::ExtractionYield* yield) : yield_(yield) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    yield_->Wait();
    yield_->NewIteration();
    return ceres::SOLVER_CONTINUE;
  }

 private:
  ba_internal::ExtractionYield* yield_;
};

// Squared residual norm of one observation, without loss [sigma²]; false when it lies behind.
bool ObservationChi2(const BaProblem& p, const MapBaOptions& o, const BaObservation& obs, const Parameters& x,
                     double* chi2) {
  const double* pose = x.poses.at(obs.keyframe_id).data();
  const double* point = x.points.at(obs.landmark_id).data();
  double r[3] = {0.0, 0.0, 0.0};
  bool ok;
  if (obs.depth_m > 0.0) {
    ok = ba_internal::ReprojectionDepthResidual(obs.normalised, p.focal_px, obs.inv_sigma, obs.depth_m,
                                                o.depth_bf_px_m)(pose, point, r);
  } else {
    ok = ba_internal::ReprojectionResidual(obs.normalised, p.focal_px, obs.inv_sigma)(pose, point, r);
  }
  *chi2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  return ok;
}

bool IsOutlier(const BaProblem& p, const MapBaOptions& o, const BaObservation& obs, const Parameters& x) {
  double chi2 = 0.0;
  if (!ObservationChi2(p, o, obs, x, &chi2)) return true;
  return chi2 > (obs.depth_m > 0.0 ? o.chi2_reprojection_depth : o.chi2_reprojection);
}

// The gyro's relative rotation between two keyframes (BaRotationTerm), automatic derivatives.
struct RelativeRotationCost {
  RelativeRotationCost(const Mat3& R_from_to, const Mat3& sqrt_information)
      : R_to_from_measured(R_from_to.transpose()), L(sqrt_information) {}
  template <typename T>
  bool operator()(const T* from, const T* to, T* residual) const {
    Eigen::Matrix<T, 3, 3> R_from, R_to;  // R_kf_origin, column-major as Ceres writes them
    ceres::AngleAxisToRotationMatrix(from, R_from.data());
    ceres::AngleAxisToRotationMatrix(to, R_to.data());
    const Eigen::Matrix<T, 3, 3> E = R_to_from_measured.cast<T>() * R_from * R_to.transpose();
    Eigen::Matrix<T, 3, 1> e;
    ceres::RotationMatrixToAngleAxis(E.data(), e.data());
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = L.cast<T>() * e;
    return true;
  }
  Mat3 R_to_from_measured, L;
};

// The cost objects of one solve, owned here rather than by the problem: one allocation for all
// of them and one robust loss per kind instead of one per observation.
struct CostStore {
  CostStore(const MapBaOptions& o, ba_internal::ExtractionYield* yield)
      : reprojection_loss(std::sqrt(o.chi2_reprojection)),
        depth_loss(std::sqrt(o.chi2_reprojection_depth)),
        yield(yield) {}
  // Deques: elements never move, and they are allocated in chunks.
  std::deque<ba_internal::AnalyticReprojectionCost> reprojection;
  std::deque<ba_internal::AnalyticReprojectionDepthCost> depth;
  std::deque<std::unique_ptr<ceres::CostFunction>> rotation;  // the gyro's relative rotations
  ceres::HuberLoss reprojection_loss;
  ceres::HuberLoss depth_loss;
  ba_internal::ExtractionYield* yield;  // every observation's evaluation waits on it
};

// The problem over the active observations; residual block ids in `blocks` (null where inactive).
void BuildProblem(const BaProblem& p, const MapBaOptions& o, const std::vector<char>& active, Parameters* x,
                  CostStore* costs, ceres::Problem* problem, std::vector<ceres::ResidualBlockId>* blocks) {
  blocks->assign(p.observations.size(), nullptr);
  for (size_t i = 0; i < p.observations.size(); ++i) {
    if (!active[i]) continue;
    const BaObservation& obs = p.observations[i];
    double* pose = x->poses.at(obs.keyframe_id).data();
    double* point = x->points.at(obs.landmark_id).data();
    if (obs.depth_m > 0.0) {
      costs->depth.emplace_back(obs.normalised, p.focal_px, obs.inv_sigma, obs.depth_m, o.depth_bf_px_m, costs->yield);
      (*blocks)[i] = problem->AddResidualBlock(&costs->depth.back(), &costs->depth_loss, pose, point);
    } else {
      costs->reprojection.emplace_back(obs.normalised, p.focal_px, obs.inv_sigma, costs->yield);
      (*blocks)[i] = problem->AddResidualBlock(&costs->reprojection.back(), &costs->reprojection_loss, pose, point);
    }
  }
  for (const BaRotationTerm& g : p.rotation_priors) {
    costs->rotation.push_back(std::make_unique<ceres::AutoDiffCostFunction<RelativeRotationCost, 3, 6, 6>>(
        new RelativeRotationCost(g.prior.R_target_source, g.prior.sqrt_information)));
    problem->AddResidualBlock(costs->rotation.back().get(), nullptr, x->poses.at(g.from).data(),
                              x->poses.at(g.to).data());
  }
  // Ceres finds the Schur ordering itself, from the blocks' insertion order: deterministic (an
  // explicit ParameterBlockOrdering orders each group by address, which varies between runs).
  for (auto& [id, pose] : x->poses) {
    if (p.IsFixed(id) && problem->HasParameterBlock(pose.data())) problem->SetParameterBlockConstant(pose.data());
  }
}

// Levenberg–Marquardt on the problem. Returns false when Ceres reports a failure.
bool RunPass(int iterations, const std::atomic<bool>* cancel, ba_internal::ExtractionYield* yield,
             ceres::Problem* problem, ceres::Solver::Summary* summary) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;  // few keyframes: the reduced camera system is small and dense
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.max_num_iterations = iterations;
  so.num_threads = 1;  // deterministic, and the other core is the tracker's
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  CancelCallback callback(cancel);
  so.callbacks.push_back(&callback);
  HoldCallback hold_callback(yield);
  so.callbacks.push_back(&hold_callback);
  ceres::Solve(so, problem, summary);
  Logger("map")->trace("BA pass: {}", summary->FullReport());
  return summary->termination_type != ceres::FAILURE && summary->termination_type != ceres::USER_FAILURE;
}

}  // namespace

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
  Parameters x;
  for (const auto& [id, T] : p.T_origin_kf) PoseToParameters(T.inverse(), x.poses[id].data());
  for (const auto& [id, pt] : p.landmarks) x.points[id] = {pt.x(), pt.y(), pt.z()};
  // Observations behind their camera at the start cannot be evaluated: outliers from the outset.
  std::vector<char> active(p.observations.size(), 1);
  int num_active = 0;
  for (size_t i = 0; i < p.observations.size(); ++i) {
    double chi2 = 0.0;
    active[i] = ObservationChi2(p, o, p.observations[i], x, &chi2) ? 1 : 0;
    num_active += active[i];
  }
  if (num_active == 0 || static_cast<int>(p.fixed.size()) >= static_cast<int>(p.T_origin_kf.size())) {
    result.failure = "nothing to optimise";
    return;
  }
  ceres::Problem::Options po;
  po.enable_fast_removal = true;                              // the second pass removes the outliers' blocks
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // CostStore owns them
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ba_internal::ExtractionYield yield(hold, o.extraction_yield_ms);
  CostStore costs(o, &yield);  // outlives the problem, which is destroyed first
  ceres::Problem problem(po);
  std::vector<ceres::ResidualBlockId> blocks;
  BuildProblem(p, o, active, &x, &costs, &problem, &blocks);
  ceres::Solver::Summary first;
  if (!RunPass(o.first_pass_iterations, cancel, &yield, &problem, &first)) {
    result.failure = cancel && cancel->load() ? "cancelled" : "first pass: " + first.message;
    return;
  }
  result.initial_cost = first.initial_cost;
  result.final_cost = first.final_cost;
  result.iterations = static_cast<int>(first.iterations.size()) - 1;  // iterations[0] is the start
  int removed = 0;
  for (size_t i = 0; i < p.observations.size(); ++i) {
    if (!active[i] || !IsOutlier(p, o, p.observations[i], x)) continue;
    active[i] = 0;
    problem.RemoveResidualBlock(blocks[i]);
    ++removed;
  }
  // Without outliers the first pass has converged or used its iterations: the second continues it.
  if (o.second_pass_iterations > 0 && !(cancel && cancel->load()) &&
      (removed > 0 || first.termination_type == ceres::NO_CONVERGENCE)) {
    ceres::Solver::Summary second;
    if (!RunPass(o.second_pass_iterations, cancel, &yield, &problem, &second)) {
      result.failure = cancel && cancel->load() ? "cancelled" : "second pass: " + second.message;
      return;
    }
    result.final_cost = second.final_cost;
    result.iterations += static_cast<int>(second.iterations.size()) - 1;
  }
  if (cancel && cancel->load()) {
    result.failure = "cancelled";
    return;
  }
  for (size_t i = 0; i < p.observations.size(); ++i) {
    const BaObservation& obs = p.observations[i];
    if (!active[i] || IsOutlier(p, o, obs, x)) result.outliers.emplace_back(obs.landmark_id, obs.keyframe_id);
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
  BaResult result;
  Solve(o, p, cancel, hold, &result);
  result.solve_ms = sw.ElapsedMs();
  return result;
}

}  // namespace mmvo
