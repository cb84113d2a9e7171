// The window BA's own Levenberg–Marquardt solver (solver name `schur_lm`): normal equations in
// fixed-size blocks, the landmarks eliminated by their 3x3 blocks (Schur complement), the reduced
// camera system dense over the free keyframes, the trust region as Ceres runs it.
//
// Per linearisation, with r and J each observation's residual and Jacobians scaled by the Huber
// weight sqrt(rho'(|r|²)) (what Ceres' corrector does for a loss with rho'' <= 0):
//   H_pp += J_pᵀJ_p, H_ll += J_lᵀJ_l, W = J_pᵀJ_l (6x3), g = Jᵀr.
// Per step, with D = clamp(diag H, 1e-6, 1e32) / radius:
//   S = H_pp + D_p - sum_l W (H_ll + D_l)^-1 Wᵀ,  S dx_p = -g_p + sum_l W (H_ll + D_l)^-1 g_l,
//   dx_l = (H_ll + D_l)^-1 (-g_l - Wᵀ dx_p),
// and the model's decrease is ½ (-gᵀdx + dxᵀD dx). A step is taken when the cost falls by more
// than 1e-3 of that; the radius then grows by 1 / max(1/3, 1 - (2ρ - 1)³), else it shrinks by a
// factor that doubles with each refusal. A pass ends on max_iterations steps or when the cost
// changes by <= 1e-6 of itself, the gradient's largest entry is <= 1e-10, or the step is <= 1e-8
// (|x| + 1e-8): Ceres' defaults.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <memory>

#include "map/ba_solver.h"

namespace mmvo {
namespace ba_internal {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat63 = Eigen::Matrix<double, 6, 3>;
using Mat66 = Eigen::Matrix<double, 6, 6>;
using RowMat36 = Eigen::Matrix<double, 3, 6, Eigen::RowMajor>;
using RowMat33 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

constexpr double kMinDiagonal = 1e-6, kMaxDiagonal = 1e32;
constexpr double kInitialRadius = 1e4, kMaxRadius = 1e16, kMinRadius = 1e-32;
constexpr double kMinRelativeDecrease = 1e-3;
constexpr double kFunctionTolerance = 1e-6, kGradientTolerance = 1e-10, kParameterTolerance = 1e-8;

// One observation: a landmark seen by a keyframe.
struct Term {
  ObservationModel model;
  double huber = 1.0;  // the Huber loss's scale a (rho(s) = s up to a², 2a sqrt(s) - a² beyond)
  int pose = -1;       // free keyframe index; -1: the keyframe is held constant
  int slot = -1;       // its PoseLinearisation (free keyframes first, then the constant ones)
  int point = -1;
  int w = -1;  // its W block (free keyframes only)
  bool active = true;
};

// The gyro's rotation between two keyframes (no loss).
struct RotationTerm {
  std::unique_ptr<ceres::CostFunction> cost;
  int from = -1, to = -1;  // free indices (-1: constant)
  double* from_params = nullptr;
  double* to_params = nullptr;
};

double Clamp(double d) { return std::min(std::max(d, kMinDiagonal), kMaxDiagonal); }

// Huber: rho(|r|²) and the weight sqrt(rho') the residual and its Jacobians are scaled by.
double Huber(double s, double a, double* sqrt_weight) {
  if (s <= a * a) {
    *sqrt_weight = 1.0;
    return s;
  }
  const double norm = std::sqrt(s);
  *sqrt_weight = std::sqrt(a / norm);
  return 2.0 * a * norm - a * a;
}

class SchurLmSolver : public BaSolver {
 public:
  SchurLmSolver(const BaProblem& p, const MapBaOptions& o, const std::vector<char>& active, BaParameters* x,
                const std::atomic<bool>* cancel, ExtractionYield* yield)
      : cancel_(cancel), yield_(yield) {
    std::map<int, int> pose_index, point_index, slot_of;
    for (auto& [id, pose] : x->poses) {
      if (p.IsFixed(id)) continue;
      pose_index[id] = slot_of[id] = static_cast<int>(free_poses_.size());
      free_poses_.push_back(pose.data());
    }
    linearisations_.resize(free_poses_.size());
    for (auto& [id, pose] : x->poses) {
      if (!p.IsFixed(id)) continue;
      slot_of[id] = static_cast<int>(linearisations_.size());
      linearisations_.emplace_back().Set(pose.data(), false);  // constant: once
    }
    for (auto& [id, point] : x->points) {
      point_index[id] = static_cast<int>(points_.size());
      points_.push_back(point.data());
    }
    term_of_observation_.assign(p.observations.size(), -1);
    for (size_t i = 0; i < p.observations.size(); ++i) {
      if (!active[i]) continue;
      const BaObservation& obs = p.observations[i];
      Term t;
      t.model = ModelOf(obs, p.focal_px, o.depth_bf_px_m);
      t.huber = std::sqrt(t.model.rows == 3 ? o.chi2_reprojection_depth : o.chi2_reprojection);
      const auto free = pose_index.find(obs.keyframe_id);
      t.pose = free == pose_index.end() ? -1 : free->second;
      t.slot = slot_of.at(obs.keyframe_id);
      t.point = point_index.at(obs.landmark_id);
      term_of_observation_[i] = static_cast<int>(terms_.size());
      terms_.push_back(t);
    }
    for (const BaRotationTerm& g : p.rotation_priors) {
      RotationTerm r;
      r.cost.reset(MakeRelativeRotationCost(g.prior));
      const auto from = pose_index.find(g.from), to = pose_index.find(g.to);
      r.from = from == pose_index.end() ? -1 : from->second;
      r.to = to == pose_index.end() ? -1 : to->second;
      if (r.from < 0 && r.to < 0) continue;  // constant: changes no step
      r.from_params = x->poses.at(g.from).data();
      r.to_params = x->poses.at(g.to).data();
      rotations_.push_back(std::move(r));
    }
    const int n = static_cast<int>(free_poses_.size());
    H_pp_.resize(6 * n, 6 * n);
    g_p_.resize(6 * n);
    H_ll_.resize(points_.size());
    g_l_.resize(points_.size());
    // Each landmark's terms with a free keyframe, contiguous (what the elimination visits).
    free_begin_.assign(points_.size() + 1, 0);
    for (const Term& t : terms_) {
      if (t.pose >= 0) ++free_begin_[t.point + 1];
    }
    for (size_t l = 0; l < points_.size(); ++l) free_begin_[l + 1] += free_begin_[l];
    free_terms_.resize(free_begin_.back());
    std::vector<int> cursor(free_begin_.begin(), free_begin_.end() - 1);
    for (size_t k = 0; k < terms_.size(); ++k) {
      Term& t = terms_[k];
      if (t.pose < 0) continue;
      t.w = cursor[t.point]++;
      free_terms_[t.w] = static_cast<int>(k);
    }
    W_.resize(free_terms_.size());
    A_inv_.resize(points_.size());
    D_l_.resize(points_.size());
    dx_p_.resize(6 * n);
    dx_l_.resize(points_.size());
  }

  void Deactivate(size_t i) override {
    if (term_of_observation_[i] >= 0) terms_[term_of_observation_[i]].active = false;
  }

  PassSummary RunPass(int max_iterations) override {
    PassSummary s;
    double cost = 0.0;
    if (!Linearise(&cost)) {
      s.message = "an observation could not be evaluated at the start";
      return s;
    }
    s.initial_cost = s.final_cost = cost;
    s.ok = true;
    if (GradientMaxNorm() <= kGradientTolerance) {
      s.converged = true;
      return s;
    }
    double radius = kInitialRadius, decrease = 2.0;
    while (s.iterations < max_iterations) {
      if (cancel_ && cancel_->load()) {
        s.ok = false;
        s.message = "cancelled";
        break;
      }
      yield_->Wait();
      yield_->NewIteration();
      ++s.iterations;
      double predicted = 0.0;
      const bool solved = SolveStep(radius, &predicted);
      if (solved && StepNorm() <= kParameterTolerance * (ParameterNorm() + kParameterTolerance)) {
        s.converged = true;
        break;
      }
      double new_cost = 0.0;
      bool taken = false;
      if (solved && predicted > 0.0) {
        Backup();
        ApplyStep();
        if (EvaluateCost(&new_cost)) {
          const double rho = (cost - new_cost) / predicted;
          taken = rho > kMinRelativeDecrease;
          if (taken) {
            radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
            decrease = 2.0;
          }
        }
        if (!taken) Restore();
      }
      if (!taken) {
        radius /= decrease;
        decrease *= 2.0;
        if (radius < kMinRadius) {
          s.converged = true;
          break;
        }
        continue;
      }
      const double change = cost - new_cost;
      if (!Linearise(&cost)) {  // cannot happen: the cost was just evaluated here
        s.ok = false;
        s.message = "an observation could not be evaluated after a step";
        break;
      }
      s.final_cost = cost;
      if (std::abs(change) <= kFunctionTolerance * (cost + change) || GradientMaxNorm() <= kGradientTolerance) {
        s.converged = true;
        break;
      }
    }
    s.final_cost = cost;
    return s;
  }

 private:
  // One observation's residual (Huber-weighted) and, with `J_p` / `J_l`, its weighted Jacobians;
  // adds ½ rho to *cost. False when the landmark lies behind the keyframe.
  bool EvaluateTerm(const Term& t, double* r, RowMat36* J_p, RowMat33* J_l, double* cost) const {
    yield_->Wait();
    if (!EvaluateObservation(t.model, linearisations_[t.slot], points_[t.point], r, J_p ? J_p->data() : nullptr,
                             J_l ? J_l->data() : nullptr)) {
      return false;
    }
    const int rows = t.model.rows;
    double sq = 0.0;
    for (int k = 0; k < rows; ++k) sq += r[k] * r[k];
    double w = 1.0;
    *cost += 0.5 * Huber(sq, t.huber, &w);
    if (w != 1.0) {
      for (int k = 0; k < rows; ++k) r[k] *= w;
      if (J_p) *J_p *= w;
      if (J_l) *J_l *= w;
    }
    return true;
  }

  // The free keyframes' rotations (and Jacobians) at the current parameters.
  void SetFreePoses(bool with_jacobians) {
    for (size_t i = 0; i < free_poses_.size(); ++i) linearisations_[i].Set(free_poses_[i], with_jacobians);
  }

  bool EvaluateCost(double* cost) {
    *cost = 0.0;
    SetFreePoses(false);
    double r[3];
    for (const Term& t : terms_) {
      if (t.active && !EvaluateTerm(t, r, nullptr, nullptr, cost)) return false;
    }
    for (const RotationTerm& g : rotations_) {
      const double* params[2] = {g.from_params, g.to_params};
      double e[3];
      if (!g.cost->Evaluate(params, e, nullptr)) return false;
      *cost += 0.5 * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    }
    return true;
  }

  // The normal equations' blocks at the current parameters, and the cost there.
  bool Linearise(double* cost) {
    *cost = 0.0;
    SetFreePoses(true);
    H_pp_.setZero();
    g_p_.setZero();
    for (size_t l = 0; l < points_.size(); ++l) {
      H_ll_[l].setZero();
      g_l_[l].setZero();
    }
    double r[3];
    RowMat36 J_p;
    RowMat33 J_l;
    for (size_t k = 0; k < terms_.size(); ++k) {
      const Term& t = terms_[k];
      if (!t.active) continue;
      J_p.setZero();
      J_l.setZero();
      if (!EvaluateTerm(t, r, t.pose >= 0 ? &J_p : nullptr, &J_l, cost)) return false;
      const Vec3 rv(r[0], r[1], t.model.rows == 3 ? r[2] : 0.0);  // 2 rows: row 2 of the Jacobians stays 0
      H_ll_[t.point].noalias() += J_l.transpose() * J_l;
      g_l_[t.point].noalias() += J_l.transpose() * rv;
      if (t.pose < 0) continue;
      H_pp_.block<6, 6>(6 * t.pose, 6 * t.pose).noalias() += J_p.transpose() * J_p;
      g_p_.segment<6>(6 * t.pose).noalias() += J_p.transpose() * rv;
      W_[t.w].noalias() = J_p.transpose() * J_l;
    }
    for (const RotationTerm& g : rotations_) {
      const double* params[2] = {g.from_params, g.to_params};
      double e[3];
      RowMat36 J_from = RowMat36::Zero(), J_to = RowMat36::Zero();
      double* jacobians[2] = {g.from >= 0 ? J_from.data() : nullptr, g.to >= 0 ? J_to.data() : nullptr};
      if (!g.cost->Evaluate(params, e, jacobians)) return false;
      *cost += 0.5 * (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      const Eigen::Map<const Vec3> ev(e);
      if (g.from >= 0) {
        H_pp_.block<6, 6>(6 * g.from, 6 * g.from).noalias() += J_from.transpose() * J_from;
        g_p_.segment<6>(6 * g.from).noalias() += J_from.transpose() * ev;
      }
      if (g.to >= 0) {
        H_pp_.block<6, 6>(6 * g.to, 6 * g.to).noalias() += J_to.transpose() * J_to;
        g_p_.segment<6>(6 * g.to).noalias() += J_to.transpose() * ev;
      }
      if (g.from >= 0 && g.to >= 0) {
        const Mat66 c = J_from.transpose() * J_to;
        H_pp_.block<6, 6>(6 * g.from, 6 * g.to) += c;
        H_pp_.block<6, 6>(6 * g.to, 6 * g.from) += c.transpose();
      }
    }
    return true;
  }

  // The damped step by the Schur complement; *predicted the model's cost decrease. False when the
  // damped system is not positive definite.
  bool SolveStep(double radius, double* predicted) {
    const int n = static_cast<int>(free_poses_.size());
    Eigen::MatrixXd S = H_pp_;
    Eigen::VectorXd rhs = -g_p_;
    Eigen::VectorXd D_p(6 * n);
    for (int i = 0; i < 6 * n; ++i) {
      D_p(i) = Clamp(H_pp_(i, i)) / radius;
      S(i, i) += D_p(i);
    }
    double damping = 0.0;  // dxᵀ D dx, summed below
    std::vector<Vec3>& D_l = D_l_;
    for (size_t l = 0; l < points_.size(); ++l) {
      Mat3 A = H_ll_[l];
      for (int k = 0; k < 3; ++k) {
        D_l[l](k) = Clamp(A(k, k)) / radius;
        A(k, k) += D_l[l](k);
      }
      Eigen::LLT<Mat3> llt(A);
      if (llt.info() != Eigen::Success) return false;
      A_inv_[l] = llt.solve(Mat3::Identity());
      const Vec3 b_l = -g_l_[l];
      for (int a = free_begin_[l]; a < free_begin_[l + 1]; ++a) {
        const Term& ta = terms_[free_terms_[a]];
        if (!ta.active) continue;
        const Mat63 V = W_[a] * A_inv_[l];
        rhs.segment<6>(6 * ta.pose).noalias() -= V * b_l;
        for (int b = free_begin_[l]; b < free_begin_[l + 1]; ++b) {
          const Term& tb = terms_[free_terms_[b]];
          if (!tb.active || tb.pose < ta.pose) continue;  // the upper triangle; mirrored below
          S.block<6, 6>(6 * ta.pose, 6 * tb.pose).noalias() -= V * W_[b].transpose();
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) S.block<6, 6>(6 * j, 6 * i) = S.block<6, 6>(6 * i, 6 * j).transpose();
    }
    if (n > 0) {
      Eigen::LLT<Eigen::MatrixXd> llt(S);
      if (llt.info() != Eigen::Success) return false;
      dx_p_ = llt.solve(rhs);
    }
    double gain = -g_p_.dot(dx_p_);
    damping += dx_p_.dot(D_p.cwiseProduct(dx_p_));
    for (size_t l = 0; l < points_.size(); ++l) {
      Vec3 b = -g_l_[l];
      for (int a = free_begin_[l]; a < free_begin_[l + 1]; ++a) {
        const Term& ta = terms_[free_terms_[a]];
        if (ta.active) b.noalias() -= W_[a].transpose() * dx_p_.segment<6>(6 * ta.pose);
      }
      dx_l_[l] = A_inv_[l] * b;
      gain -= g_l_[l].dot(dx_l_[l]);
      damping += dx_l_[l].dot(D_l[l].cwiseProduct(dx_l_[l]));
    }
    if (!std::isfinite(gain) || !std::isfinite(damping)) return false;
    *predicted = 0.5 * (gain + damping);
    return true;
  }

  double GradientMaxNorm() const {
    double m = g_p_.size() > 0 ? g_p_.cwiseAbs().maxCoeff() : 0.0;
    for (const Vec3& g : g_l_) m = std::max(m, g.cwiseAbs().maxCoeff());
    return m;
  }

  double StepNorm() const {
    double sq = dx_p_.squaredNorm();
    for (const Vec3& d : dx_l_) sq += d.squaredNorm();
    return std::sqrt(sq);
  }

  double ParameterNorm() const {
    double sq = 0.0;
    for (const double* p : free_poses_) sq += Eigen::Map<const Vec6>(p).squaredNorm();
    for (const double* p : points_) sq += Eigen::Map<const Vec3>(p).squaredNorm();
    return std::sqrt(sq);
  }

  void Backup() {
    saved_.clear();
    for (const double* p : free_poses_) saved_.insert(saved_.end(), p, p + 6);
    for (const double* p : points_) saved_.insert(saved_.end(), p, p + 3);
  }

  void Restore() {
    const double* s = saved_.data();
    for (double* p : free_poses_) {
      std::copy(s, s + 6, p);
      s += 6;
    }
    for (double* p : points_) {
      std::copy(s, s + 3, p);
      s += 3;
    }
  }

  void ApplyStep() {
    for (size_t i = 0; i < free_poses_.size(); ++i) Eigen::Map<Vec6>(free_poses_[i]) += dx_p_.segment<6>(6 * i);
    for (size_t l = 0; l < points_.size(); ++l) Eigen::Map<Vec3>(points_[l]) += dx_l_[l];
  }

  const std::atomic<bool>* cancel_;
  ExtractionYield* yield_;
  std::vector<double*> free_poses_;                // the parameters of the keyframes that move
  std::vector<PoseLinearisation> linearisations_;  // free keyframes (at the current parameters), then constant
  std::vector<double*> points_;
  std::vector<Term> terms_;
  std::vector<int> term_of_observation_;  // -1: not in the problem
  std::vector<int> free_terms_;  // terms with a free keyframe, by landmark: free_begin_[l] .. free_begin_[l + 1]
  std::vector<int> free_begin_;
  std::vector<RotationTerm> rotations_;
  // The normal equations at the last linearisation point.
  Eigen::MatrixXd H_pp_;
  Eigen::VectorXd g_p_;
  std::vector<Mat3> H_ll_;
  std::vector<Vec3> g_l_;
  std::vector<Mat63> W_;  // J_pᵀJ_l per free_terms_ entry
  // The last step.
  std::vector<Mat3> A_inv_;
  std::vector<Vec3> D_l_;  // the landmarks' damping
  Eigen::VectorXd dx_p_;
  std::vector<Vec3> dx_l_;
  std::vector<double> saved_;
};

}  // namespace

std::unique_ptr<BaSolver> MakeSchurLmSolver(const BaProblem& problem, const MapBaOptions& options,
                                            const std::vector<char>& active, BaParameters* x,
                                            const std::atomic<bool>* cancel, ExtractionYield* yield) {
  return std::make_unique<SchurLmSolver>(problem, options, active, x, cancel, yield);
}

}  // namespace ba_internal
}  // namespace mmvo
