#include "mmvo/imu/inertial_estimator.h"

#include <spdlog/spdlog.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "mmvo/core/logging.h"

namespace mmvo {

namespace {

constexpr double kGravity_m_s2 = 9.81;
constexpr double kMaxPairResidualRad = 0.03;     // a visual rotation this far off the gyro's is an outlier
constexpr double kMaxGravityOutlier_m_s2 = 1.0;  // a triple this far from the running estimate is dropped
constexpr int kMaxWarnings = 5;
constexpr double kBiasSigmaUnknown_rad_s = 5e-3;    // gyro bias before it is estimated (1 sigma)
constexpr double kBiasSigmaEstimated_rad_s = 5e-4;  // after
constexpr double kCheckSpan_s = 0.5;                // the consistency checks' longer pairs

Isometry3 FromState(const NavState& s) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = s.R;
  T.translation() = s.p;
  return T;
}

}  // namespace

InertialEstimator::InertialEstimator(const ImuOptions& options)
    : options_(options),
      T_cam_imu_(options.T_cam_imu.T_cam_imu()),
      T_imu_cam_(T_cam_imu_.inverse()),
      stream_(options) {}

void InertialEstimator::AddSample(const ImuSample& sample) {
  if (dropped_) return;
  std::string why;
  if (!stream_.Add(sample, &why)) {
    if (warned_ < kMaxWarnings) {
      ++warned_;
      Logger("imu")->warn("{}{}", why, warned_ == kMaxWarnings ? " (further rejections are only counted)" : "");
    }
    return;
  }
  if (sample.has_accel) {
    consistency_.AddAccelMagnitude(sample.timestamp_s, sample.accel_m_s2.norm());
    if (sample.has_gyro) consistency_.AddImuSample(sample.timestamp_s, sample.gyro_rad_s, sample.accel_m_s2);
    if (!consistency_.Verdict().empty()) Drop(consistency_.Verdict());
  }
}

void InertialEstimator::Drop(const std::string& why) {
  if (dropped_) return;
  dropped_ = true;
  dropped_reason_ = why;
  Logger("imu")->warn("{}; the IMU is not used from here on (vision only)", why);
  Reset();
}

void InertialEstimator::CheckAgainstVision() {
  // The newest visual record against the visual one before it and against the newest one at least
  // kCheckSpan_s before it that no earlier span pair covers (each linked by the IMU).
  const size_t j = history_.size() - 1;
  const auto Check = [&](int i, ImuConsistency* check) {
    ImuPreintegration pre(bg_, Vec3::Zero());
    if (i < 0 || !Between(static_cast<size_t>(i), j, &pre)) return false;
    const Mat3 R_visual = history_[static_cast<size_t>(i)].state.R.transpose() * history_[j].state.R;
    check->AddRotationPair(R_visual, pre.dR());
    if (!check->Verdict().empty()) Drop(check->Verdict());
    return true;
  };
  if (Check(VisualBefore(j, 1e-9), &consistency_) && dropped_) return;
  const int span_start = VisualBefore(j, kCheckSpan_s);
  if (span_start >= 0 && history_[static_cast<size_t>(span_start)].t >= last_span_end_ &&
      Check(span_start, &span_consistency_)) {
    last_span_end_ = history_[j].t;
  }
}

bool InertialEstimator::BeginFrame(double t_cam) {
  t_frame_ = t_cam + options_.time_offset_s;
  frame_ok_ = false;
  if (dropped_) return false;
  if (history_.empty()) {
    // No origin (before the first frame, or lost): keep only what an alignment could need.
    stream_.DropBefore(t_frame_ - std::max(options_.align_window_s, options_.max_gap_s) - 1.0);
    return false;
  }
  std::string why;
  frame_ok_ = stream_.Integrate(history_.back().t, t_frame_, bg_, Vec3::Zero(), &frame_preint_, &why);
  if (!frame_ok_ && !stream_.empty() && warned_ < kMaxWarnings) {
    ++warned_;
    Logger("imu")->warn("{}: vision only for this frame", why);
  }
  if (frame_ok_) ++frames_with_imu_;
  return frame_ok_;
}

bool InertialEstimator::Predict(const Isometry3& T_origin_cam_cv, Isometry3* T_origin_cam, bool* full) const {
  if (!frame_ok_ || history_.empty()) return false;
  const Record& last = history_.back();
  const bool have_full = gravity_.has_value() && last.velocity_known && stream_.has_accel();
  const NavState next =
      frame_preint_.Predict(last.state, have_full ? *gravity_ : Vec3::Zero(), bg_, have_full ? ba_ : Vec3::Zero());
  Isometry3 T = FromState(next) * T_imu_cam_;
  if (!have_full)
    T.translation() = T_origin_cam_cv.translation() + T.linear() * T_cam_imu_.translation() -
                      T_origin_cam_cv.linear() * T_cam_imu_.translation();
  *T_origin_cam = T;
  if (full) *full = have_full;
  return true;
}

bool InertialEstimator::GyroRotationBetween(double t_from_cam, double t_to_cam, Mat3* R_from_to,
                                            Mat3* covariance) const {
  if (dropped_ || history_.empty()) return false;
  const double t_from = t_from_cam + options_.time_offset_s, t_to = t_to_cam + options_.time_offset_s;
  // The IMU attitude at t_to: the current frame's (BeginFrame) or a record's, and its chain.
  Mat3 R_to;
  int chain = -1;
  if (frame_ok_ && std::abs(t_to - t_frame_) < 1e-6) {
    R_to = history_.back().R_gyro * frame_preint_.dR();
    chain = history_.back().chain;
  } else {
    for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
      if (std::abs(it->t - t_to) < 1e-6) {
        R_to = it->R_gyro;
        chain = it->chain;
        break;
      }
    }
    if (chain < 0) return false;
  }
  for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
    if (std::abs(it->t - t_from) > 1e-6) continue;
    if (it->chain != chain) return false;  // the gyro missed an interval in between
    const Mat3& R_ci = T_cam_imu_.linear();
    *R_from_to = R_ci * (it->R_gyro.transpose() * R_to) * R_ci.transpose();
    // Before the bias is estimated it is known to a BMI055's typical offset; after, to its fit.
    const double sigma_bg = bias_estimated_ ? kBiasSigmaEstimated_rad_s : kBiasSigmaUnknown_rad_s;
    const double dt = std::abs(t_to - it->t);
    const double var = options_.gyro_noise_density * options_.gyro_noise_density * dt + sigma_bg * sigma_bg * dt * dt;
    *covariance = var * Mat3::Identity();
    return true;
  }
  return false;
}

void InertialEstimator::EndFrame(double t_cam, const Isometry3& T_origin_cam, bool visual) {
  if (dropped_) return;
  const double t = t_cam + options_.time_offset_s;
  Record rec;
  rec.t = t;
  const Isometry3 T_origin_imu = T_origin_cam * T_cam_imu_;
  rec.state.R = T_origin_imu.linear();
  rec.state.p = T_origin_imu.translation();
  rec.visual = visual;
  const bool covered = frame_ok_ && !history_.empty() && std::abs(t - t_frame_) < 1e-9;
  if (covered) {
    rec.linked = true;
    rec.from_prev = frame_preint_;
    rec.R_gyro = history_.back().R_gyro * frame_preint_.dR();
    rec.chain = history_.back().chain;
    used_ = true;
    // Velocity carried forward by the IMU; replaced by the visual estimate below where there is one.
    const Record& last = history_.back();
    if (last.velocity_known && gravity_ && stream_.has_accel()) {
      rec.state.v = frame_preint_.Predict(last.state, *gravity_, bg_, ba_).v;
      rec.velocity_known = true;
    }
  }
  if (!visual) {
    if (covered) ++predicted_frames_;
    bridged_since_visual_ = bridged_since_visual_ && covered;
  } else {
    bridged_since_visual_ = true;
  }
  if (!covered) rec.chain = next_chain_++;
  history_.push_back(rec);
  const double keep = std::max({options_.bias_window_s, options_.gravity_window_s, 2.0 * options_.init_spacing_s,
                                options_.bias_pair_s}) +
                      0.5;
  while (history_.size() > 2 && history_.front().t < t - keep) history_.pop_front();
  stream_.DropBefore(history_.front().t - options_.max_gap_s);
  frame_ok_ = false;
  if (visual) {
    CheckAgainstVision();
    if (dropped_) return;
    UpdateGyroBias();
    UpdateGravityAndVelocity(&history_.back());
  }
}

bool InertialEstimator::GravityAlignment(double t_cam, double window_s, Mat3* R_aligned_cam) const {
  if (dropped_) return false;
  const double t = t_cam + options_.time_offset_s;
  Vec3 mean_imu;
  if (!stream_.MeanAccel(t - window_s, t, &mean_imu, bg_) || mean_imu.norm() < 0.5 * kGravity_m_s2) return false;
  // The specific force at rest points up: the up direction in the camera frame.
  const Vec3 up = (T_cam_imu_.linear() * mean_imu).normalized();
  // Horizontal heading: the optical axis without its vertical part (the camera's x axis when it
  // looks straight up or down).
  Vec3 forward = Vec3::UnitZ() - Vec3::UnitZ().dot(up) * up;
  if (forward.norm() < 0.1) forward = Vec3::UnitX() - Vec3::UnitX().dot(up) * up;
  forward.normalize();
  Mat3 R_cam_aligned;  // columns: the aligned frame's axes in camera coordinates
  R_cam_aligned.col(0) = forward;
  R_cam_aligned.col(1) = up.cross(forward);
  R_cam_aligned.col(2) = up;
  *R_aligned_cam = R_cam_aligned.transpose();
  return true;
}

void InertialEstimator::Reset() {
  history_.clear();
  gravity_rows_.clear();
  bias_pairs_.clear();
  gravity_.reset();
  first_gravity_t_ = -1.0;
  frame_ok_ = false;
  bridged_since_visual_ = true;
}

void InertialEstimator::Transform(const Isometry3& T_new_old) {
  for (Record& r : history_) {
    r.state.R = T_new_old.linear() * r.state.R;
    r.state.p = T_new_old * r.state.p;
    r.state.v = T_new_old.linear() * r.state.v;
  }
}

bool InertialEstimator::Between(size_t a, size_t b, ImuPreintegration* out) const {
  *out = ImuPreintegration(bg_, Vec3::Zero());
  for (size_t k = a + 1; k <= b; ++k) {
    if (!history_[k].linked) return false;
    if (k == a + 1) {
      *out = history_[k].from_prev;
    } else {
      out->Append(history_[k].from_prev, /*with_covariance=*/false);
    }
  }
  return b > a;
}

int InertialEstimator::VisualBefore(size_t b, double spacing) const {
  for (size_t k = b; k-- > 0;) {
    if (!history_[k + 1].linked) return -1;  // the chain back to b is broken
    if (history_[k].visual && history_[b].t - history_[k].t >= spacing) return static_cast<int>(k);
  }
  return -1;
}

void InertialEstimator::UpdateGyroBias() {
  // The newest pair: this frame and the newest visual frame bias_pair_s before it.
  const size_t j = history_.size() - 1;
  const int i = VisualBefore(j, options_.bias_pair_s);
  BiasPair pair;
  if (i >= 0 && Between(static_cast<size_t>(i), j, &pair.pre)) {
    pair.t_i = history_[static_cast<size_t>(i)].t;
    pair.t_j = history_[j].t;
    pair.R_ij = history_[static_cast<size_t>(i)].state.R.transpose() * history_[j].state.R;
    bias_pairs_.push_back(pair);
  }
  while (!bias_pairs_.empty() && bias_pairs_.front().t_i < history_[j].t - options_.bias_window_s)
    bias_pairs_.pop_front();
  // Normal equations: e(bg) = Log(dR(bg)^T R_ij) ~ Log(dR(bg0)^T R_ij) - J (bg - bg0), J = dR/dbg.
  Mat3 H = Mat3::Zero();
  Vec3 g = Vec3::Zero();
  int used = 0;
  double first = 1e300, last = -1e300;
  for (const BiasPair& p : bias_pairs_) {
    const Vec3 r0 = LogSO3(p.pre.dR().transpose() * p.R_ij);
    const Mat3& J = p.pre.dR_dbg();
    if ((r0 - J * (bg_ - p.pre.gyro_bias())).norm() > kMaxPairResidualRad) continue;  // a visual outlier
    H += J.transpose() * J;
    g += J.transpose() * (r0 + J * p.pre.gyro_bias());
    ++used;
    first = std::min(first, p.t_i);
    last = std::max(last, p.t_j);
  }
  if (used < 3 || last - first < options_.bias_min_s) return;
  // A weak prior at the current estimate keeps an ill-conditioned window (no rotation) well posed.
  const double prior = 1e-3 * H.trace() / 3.0 + 1e-12;
  H += prior * Mat3::Identity();
  g += prior * bg_;
  bg_ = H.ldlt().solve(g);
  bias_estimated_ = true;
}

void InertialEstimator::UpdateGravityAndVelocity(Record* current) {
  if (!stream_.has_accel()) return;
  const size_t k = history_.size() - 1;
  const int j = VisualBefore(k, options_.init_spacing_s);
  if (j < 0) return;
  const int i = VisualBefore(static_cast<size_t>(j), options_.init_spacing_s);
  if (i < 0) return;
  ImuPreintegration pij, pjk;
  if (!Between(static_cast<size_t>(i), static_cast<size_t>(j), &pij) || !Between(static_cast<size_t>(j), k, &pjk)) {
    return;
  }
  const Record& ri = history_[static_cast<size_t>(i)];
  const Record& rj = history_[static_cast<size_t>(j)];
  const double dij = pij.dt(), djk = pjk.dt();
  // Deltas at the current gyro bias and zero accelerometer bias; their accelerometer-bias Jacobians.
  const Vec3 dp_ij = pij.dp(bg_, Vec3::Zero()), dv_ij = pij.dv(bg_, Vec3::Zero());
  const Vec3 dp_jk = pjk.dp(bg_, Vec3::Zero()), dv_jk = pjk.dv(bg_, Vec3::Zero());
  const Vec3 a0 = (current->state.p - rj.state.p - rj.state.R * dp_jk) / djk;
  const Vec3 b0 = (rj.state.p - ri.state.p - ri.state.R * dp_ij) / dij;
  GravityRows rows;
  rows.t = current->t;
  rows.A.leftCols<3>() = 0.5 * (dij + djk) * Mat3::Identity();
  rows.A.rightCols<3>() =
      -rj.state.R * pjk.dp_dba() / djk + ri.state.R * pij.dp_dba() / dij + ri.state.R * pij.dv_dba();
  rows.b = a0 - b0 - ri.state.R * dv_ij;
  const Vec3 g_alone = rows.b / (0.5 * (dij + djk));           // the triple's gravity with ba = 0
  if (std::abs(g_alone.norm() - kGravity_m_s2) > 2.0) return;  // not gravity: a visual outlier
  if (gravity_ && (rows.b - rows.A.leftCols<3>() * *gravity_ - rows.A.rightCols<3>() * ba_).norm() >
                      kMaxGravityOutlier_m_s2 * 0.5 * (dij + djk)) {
    return;
  }
  gravity_rows_.push_back(rows);
  while (!gravity_rows_.empty() && gravity_rows_.front().t < current->t - options_.gravity_window_s) {
    gravity_rows_.pop_front();
  }
  if (first_gravity_t_ < 0.0) first_gravity_t_ = current->t;
  if (current->t - first_gravity_t_ >= options_.init_min_s) {
    SolveGravity();
    if (init_time_ < 0.0) {
      init_time_ = current->t - options_.time_offset_s;
      Logger("imu")->info(
          "gravity known at t={:.3f} ({} triples): ({:.3f}, {:.3f}, {:.3f}) m/s^2 in the origin, "
          "accelerometer bias ({:.3f}, {:.3f}, {:.3f}) m/s^2",
          init_time_, gravity_rows_.size(), gravity_->x(), gravity_->y(), gravity_->z(), ba_.x(), ba_.y(), ba_.z());
    }
  }
  if (gravity_) {
    // v_k = (p_k - p_j - R_j dp_jk(ba))/dt_jk + g dt_jk / 2 + R_j dv_jk(ba).
    const Vec3 a = a0 - rj.state.R * pjk.dp_dba() * ba_ / djk;
    current->state.v = a + 0.5 * *gravity_ * djk + rj.state.R * (dv_jk + pjk.dv_dba() * ba_);
    current->velocity_known = true;
  }
}

void InertialEstimator::SolveGravity() {
  // Weights as information: triple rows ~0.02 m/s^2, prior ba ~ 0 at 0.2 m/s^2, |g| at 1 mm/s^2.
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Mat6 H = Mat6::Zero();
  Vec6 r = Vec6::Zero();
  const double w_row = 1.0 / (0.02 * 0.02);
  for (const GravityRows& rows : gravity_rows_) {
    H += w_row * rows.A.transpose() * rows.A;
    r += w_row * rows.A.transpose() * rows.b;
  }
  H.bottomRightCorner<3, 3>() += Mat3::Identity() / (0.2 * 0.2);
  Vec6 x = H.ldlt().solve(r);
  // |g| = 9.81 along the current direction, twice (the direction moves a little with the constraint).
  for (int it = 0; it < 2; ++it) {
    const Vec3 dir = x.head<3>().normalized();
    Mat6 Hc = H;
    Vec6 rc = r;
    const double w_norm = 1.0 / (1e-3 * 1e-3);
    Hc.topLeftCorner<3, 3>() += w_norm * dir * dir.transpose();
    rc.head<3>() += w_norm * dir * kGravity_m_s2;
    x = Hc.ldlt().solve(rc);
  }
  gravity_ = x.head<3>();
  ba_ = x.tail<3>();
}

ImuStatus InertialEstimator::Status() const {
  ImuStatus s;
  s.used = used_;
  s.samples = stream_.counts();
  s.frames_with_imu = frames_with_imu_;
  s.predicted_frames = predicted_frames_;
  s.gyro_bias = bg_;
  s.gyro_bias_estimated = bias_estimated_;
  s.accel_bias = ba_;
  s.gravity_known = gravity_.has_value();
  if (gravity_) s.gravity_in_origin = gravity_->normalized();
  s.init_time_s = init_time_;
  s.dropped = dropped_;
  s.dropped_reason = dropped_reason_;
  return s;
}

}  // namespace mmvo
