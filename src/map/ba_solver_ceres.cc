// The window BA's passes through ceres::Problem (solver name `ceres`), and the gyro's rotation term.
#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <spdlog/spdlog.h>

#include <deque>
#include <memory>

#include "map/ba_solver.h"
#include "mmvo/core/logging.h"

namespace mmvo {
namespace ba_internal {

namespace {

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
  explicit HoldCallback(ExtractionYield* yield) : yield_(yield) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    yield_->Wait();
    yield_->NewIteration();
    return ceres::SOLVER_CONTINUE;
  }

 private:
  ExtractionYield* yield_;
};

class CeresSolver : public BaSolver {
 public:
  CeresSolver(const BaProblem& p, const MapBaOptions& o, const std::vector<char>& active, BaParameters* x,
              const std::atomic<bool>* cancel, ExtractionYield* yield)
      : cancel_(cancel),
        yield_(yield),
        reprojection_loss_(std::sqrt(o.chi2_reprojection)),
        depth_loss_(std::sqrt(o.chi2_reprojection_depth)),
        problem_(ProblemOptions()) {
    blocks_.assign(p.observations.size(), nullptr);
    for (size_t i = 0; i < p.observations.size(); ++i) {
      if (!active[i]) continue;
      const BaObservation& obs = p.observations[i];
      double* pose = x->poses.at(obs.keyframe_id).data();
      double* point = x->points.at(obs.landmark_id).data();
      if (obs.depth_m > 0.0) {
        depth_.emplace_back(obs.normalised, p.focal_px, obs.inv_sigma, obs.depth_m, o.depth_bf_px_m, yield);
        blocks_[i] = problem_.AddResidualBlock(&depth_.back(), &depth_loss_, pose, point);
      } else {
        reprojection_.emplace_back(obs.normalised, p.focal_px, obs.inv_sigma, yield);
        blocks_[i] = problem_.AddResidualBlock(&reprojection_.back(), &reprojection_loss_, pose, point);
      }
    }
    for (const BaRotationTerm& g : p.rotation_priors) {
      rotation_.emplace_back(MakeRelativeRotationCost(g.prior));
      problem_.AddResidualBlock(rotation_.back().get(), nullptr, x->poses.at(g.from).data(), x->poses.at(g.to).data());
    }
    // Ceres finds the Schur ordering itself, from the blocks' insertion order: deterministic (an
    // explicit ParameterBlockOrdering orders each group by address, which varies between runs).
    for (auto& [id, pose] : x->poses) {
      if (p.IsFixed(id) && problem_.HasParameterBlock(pose.data())) problem_.SetParameterBlockConstant(pose.data());
    }
  }

  PassSummary RunPass(int max_iterations) override {
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_SCHUR;  // few keyframes: the reduced camera system is small and dense
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.max_num_iterations = max_iterations;
    so.num_threads = 1;  // deterministic, and the other core is the tracker's
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    CancelCallback callback(cancel_);
    so.callbacks.push_back(&callback);
    HoldCallback hold_callback(yield_);
    so.callbacks.push_back(&hold_callback);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem_, &summary);
    Logger("map")->trace("BA pass: {}", summary.FullReport());
    PassSummary s;
    s.ok = summary.termination_type != ceres::FAILURE && summary.termination_type != ceres::USER_FAILURE;
    s.converged = summary.termination_type == ceres::CONVERGENCE;
    s.iterations = static_cast<int>(summary.iterations.size()) - 1;  // iterations[0] is the start
    s.initial_cost = summary.initial_cost;
    s.final_cost = summary.final_cost;
    s.message = summary.message;
    return s;
  }

  void Deactivate(size_t i) override {
    if (blocks_[i] == nullptr) return;
    problem_.RemoveResidualBlock(blocks_[i]);
    blocks_[i] = nullptr;
  }

 private:
  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options po;
    po.enable_fast_removal = true;                              // the second pass removes the outliers' blocks
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // this object owns them
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return po;
  }

  const std::atomic<bool>* cancel_;
  ExtractionYield* yield_;
  // The cost objects, declared before the problem so that they outlive it. Deques: elements never
  // move, and they are allocated in chunks; one robust loss per kind.
  std::deque<AnalyticReprojectionCost> reprojection_;
  std::deque<AnalyticReprojectionDepthCost> depth_;
  std::deque<std::unique_ptr<ceres::CostFunction>> rotation_;
  ceres::HuberLoss reprojection_loss_;
  ceres::HuberLoss depth_loss_;
  ceres::Problem problem_;
  std::vector<ceres::ResidualBlockId> blocks_;
};

}  // namespace

ceres::CostFunction* MakeRelativeRotationCost(const RotationPrior& prior) {
  return new ceres::AutoDiffCostFunction<RelativeRotationCost, 3, 6, 6>(
      new RelativeRotationCost(prior.R_target_source, prior.sqrt_information));
}

std::unique_ptr<BaSolver> MakeCeresSolver(const BaProblem& problem, const MapBaOptions& options,
                                          const std::vector<char>& active, BaParameters* x,
                                          const std::atomic<bool>* cancel, ExtractionYield* yield) {
  return std::make_unique<CeresSolver>(problem, options, active, x, cancel, yield);
}

}  // namespace ba_internal
}  // namespace mmvo
