#include "mmvo/eval/rpe.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "mmvo/core/error.h"

namespace mmvo {
namespace {

// Rotation angle from the quaternion, accurate also for tiny angles (acos of the trace is not).
double AngleRad(const Isometry3& T) {
  const Quat q(T.linear());
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

}  // namespace

RpeConvention ParseRpeConvention(const std::string& text) {
  if (text == "evo") return RpeConvention::kEvo;
  if (text == "tum-script") return RpeConvention::kTumScript;
  throw InvalidInput("unknown RPE convention '" + text + "' (choices: evo, tum-script)");
}

std::string RpeConventionName(RpeConvention convention) {
  return convention == RpeConvention::kTumScript ? "tum-script" : "evo";
}

std::string RpeDelta::ToString() const {
  char buf[64];
  if (in_seconds) {
    std::snprintf(buf, sizeof(buf), "%gs", value);
  } else {
    std::snprintf(buf, sizeof(buf), "%df", static_cast<int>(value));
  }
  return buf;
}

RpeDelta ParseRpeDelta(const std::string& text) {
  const std::string hint = "RPE delta '" + text + "' is not valid (use frames like 30f or seconds like 1s, 0.5s)";
  if (text.size() < 2) throw InvalidInput(hint);
  const char unit = text.back();
  const std::string number = text.substr(0, text.size() - 1);
  RpeDelta delta;
  if (unit == 'f') {
    if (!std::all_of(number.begin(), number.end(), [](unsigned char c) { return std::isdigit(c); })) {
      throw InvalidInput(hint);
    }
    const long frames = std::strtol(number.c_str(), nullptr, 10);
    if (frames < 1 || frames > 1000000) throw InvalidInput(hint + ": frames must be 1 .. 1000000");
    delta.value = static_cast<double>(frames);
    delta.in_seconds = false;
  } else if (unit == 's') {
    char* end = nullptr;
    const double seconds = std::strtod(number.c_str(), &end);
    if (end == number.c_str() || *end != '\0' || !std::isfinite(seconds)) throw InvalidInput(hint);
    if (!(seconds >= 1e-3 && seconds <= 1e6)) throw InvalidInput(hint + ": seconds must be 0.001 .. 1000000");
    delta.value = seconds;
    delta.in_seconds = true;
  } else {
    throw InvalidInput(hint);
  }
  return delta;
}

Isometry3 RelativePoseError(const Isometry3& P_i, const Isometry3& P_j, const Isometry3& Q_i, const Isometry3& Q_j,
                            RpeConvention convention) {
  const Isometry3 est_rel = P_i.inverse() * P_j;
  const Isometry3 gt_rel = Q_i.inverse() * Q_j;
  return convention == RpeConvention::kEvo ? gt_rel.inverse() * est_rel : est_rel * gt_rel.inverse();
}

double HalfMedianInterval(const std::vector<double>& stamps_s) {
  if (stamps_s.size() < 2) return 0.0;
  std::vector<double> dt;
  dt.reserve(stamps_s.size() - 1);
  for (size_t k = 1; k < stamps_s.size(); ++k) dt.push_back(stamps_s[k] - stamps_s[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return 0.5 * dt[dt.size() / 2];
}

std::vector<std::pair<int, int>> RpePairIndices(const std::vector<double>& stamps_s, const RpeDelta& delta,
                                                double tolerance_s) {
  std::vector<std::pair<int, int>> pairs;
  const int n = static_cast<int>(stamps_s.size());
  if (!delta.in_seconds) {
    const int step = static_cast<int>(delta.value);
    for (int i = 0; i + step < n; ++i) pairs.emplace_back(i, i + step);
    return pairs;
  }
  for (int i = 0; i < n; ++i) {
    const double target = stamps_s[i] + delta.value;
    const auto it = std::lower_bound(stamps_s.begin(), stamps_s.end(), target);
    int j = static_cast<int>(it - stamps_s.begin());
    // The closest stamp is the first one at or after the target, or the one before it.
    if (j == n || (j > 0 && target - stamps_s[j - 1] < stamps_s[j] - target)) --j;
    if (j > i && std::abs(stamps_s[j] - target) <= tolerance_s) pairs.emplace_back(i, j);
  }
  return pairs;
}

void UpdateRpeStats(RpeResult* result) {
  std::vector<double> trans, rot;
  trans.reserve(result->pairs.size());
  rot.reserve(result->pairs.size());
  for (const RpePair& p : result->pairs) {
    trans.push_back(p.trans_error_m);
    rot.push_back(p.rot_error_deg);
  }
  result->trans_m = ComputeErrorStats(trans);
  result->rot_deg = ComputeErrorStats(rot);
}

RpeResult ComputeRpe(const Trajectory& est, const Trajectory& gt, const RpeDelta& delta, RpeConvention convention,
                     double tolerance_s) {
  if (est.size() != gt.size()) {
    throw InvalidInput("RPE needs associated pose lists of equal length (got " + std::to_string(est.size()) +
                       " estimate, " + std::to_string(gt.size()) + " ground truth)");
  }
  std::vector<double> stamps;
  stamps.reserve(est.size());
  for (const StampedPose& p : est) stamps.push_back(p.timestamp_s);
  if (tolerance_s <= 0.0) tolerance_s = HalfMedianInterval(stamps);

  RpeResult result;
  for (const auto& [i, j] : RpePairIndices(stamps, delta, tolerance_s)) {
    const Isometry3 E =
        RelativePoseError(est[i].T_world_cam, est[j].T_world_cam, gt[i].T_world_cam, gt[j].T_world_cam, convention);
    result.pairs.push_back({i, j, E.translation().norm(), RadToDeg(AngleRad(E))});
  }
  UpdateRpeStats(&result);
  return result;
}

}  // namespace mmvo
