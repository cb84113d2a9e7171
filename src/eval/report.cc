#include "mmvo/eval/report.h"

#include <cstdarg>
#include <cstdio>

#include "core/json.h"

namespace mmvo {
namespace {

std::string Format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, args);
  va_end(args);
  return buf;
}

// RPE translation is metres per Δ; for Δ = 1 s that reads as m/s.
std::string RpeUnit(const EvaluationResult& r) {
  const RpeDelta d = ParseRpeDelta(r.options.rpe_delta);
  if (d.in_seconds && d.value == 1.0) return "m/s";
  return "m per " + d.ToString();
}

}  // namespace

std::string FormatEvaluationSummary(const EvaluationResult& r) {
  const bool sim3 = r.options.alignment == "sim3";
  std::string s = "Trajectory evaluation\n";
  s += Format("  poses          %d estimated, %d with ground truth within %.3f s, %zu origin%s\n", r.estimated_poses,
              r.associated_poses, r.options.max_diff_s, r.origins.size(), r.origins.size() == 1 ? "" : "s");
  s += Format("  %-14s rmse %.4f m  mean %.4f m  median %.4f m  max %.4f m\n", ("ATE " + r.options.alignment).c_str(),
              r.ate_m.rmse, r.ate_m.mean, r.ate_m.median, r.ate_m.max);
  if (sim3 && r.origins.size() == 1)
    s += Format("  %-14s %.6f (estimate to ground truth)\n", "Sim(3) scale", r.origins[0].scale);
  const std::string unit = RpeUnit(r);
  if (!r.rpe_missing.empty()) {
    s += Format("  %-14s no pair: %s\n", ("RPE " + r.options.rpe_delta).c_str(), r.rpe_missing.c_str());
  } else {
    s += Format("  %-14s %d pairs (%s convention)\n", ("RPE " + r.options.rpe_delta).c_str(),
                static_cast<int>(r.rpe.pairs.size()), r.options.rpe_convention.c_str());
    s += Format("    translation  rmse %.4f  mean %.4f  median %.4f  max %.4f  [%s]\n", r.rpe.trans_m.rmse,
                r.rpe.trans_m.mean, r.rpe.trans_m.median, r.rpe.trans_m.max, unit.c_str());
    s += Format("    rotation     rmse %.3f  mean %.3f  [deg per %s]\n", r.rpe.rot_deg.rmse, r.rpe.rot_deg.mean,
                r.options.rpe_delta.c_str());
  }
  if (r.completeness) {
    const CompletenessResult& c = *r.completeness;
    s += Format("  completeness   %.4f  (%d poses of %d frames with ground truth; %d frames listed)\n", c.ratio,
                c.counted_poses, c.frames_with_gt, c.frames);
  } else {
    s += "  completeness   n/a (no sequence given)\n";
  }
  if (r.origins.size() > 1 || (!r.origins.empty() && r.origins[0].origin_id != 0)) {
    s += "  origins\n";
    for (const OriginEvaluation& o : r.origins) {
      s += Format("    origin %-4d %5d poses (%d with GT)", o.origin_id, o.poses, o.associated_poses);
      if (o.completeness_share >= 0.0) s += Format("  share %.4f", o.completeness_share);
      s += Format("  ATE rmse %.4f m  RPE rmse %.4f (%d pairs)", o.ate_m.rmse, o.rpe_trans_m.rmse, o.rpe_pairs);
      if (sim3) s += Format("  scale %.4f", o.scale);
      s += "\n";
    }
  }
  return s;
}

std::string EvaluationJson(const EvaluationResult& r) {
  Json j = Json::object();
  j["ate_rmse_m"] = r.ate_m.rmse;
  j["ate_mean_m"] = r.ate_m.mean;
  j["ate_median_m"] = r.ate_m.median;
  j["ate_max_m"] = r.ate_m.max;
  j["rpe_trans_rmse_m"] = r.rpe.trans_m.rmse;
  j["rpe_trans_mean_m"] = r.rpe.trans_m.mean;
  j["rpe_trans_median_m"] = r.rpe.trans_m.median;
  j["rpe_trans_max_m"] = r.rpe.trans_m.max;
  j["rpe_rot_rmse_deg"] = r.rpe.rot_deg.rmse;
  j["rpe_rot_mean_deg"] = r.rpe.rot_deg.mean;
  j["rpe_pairs"] = static_cast<int>(r.rpe.pairs.size());
  if (!r.rpe_missing.empty()) j["rpe_missing"] = r.rpe_missing;
  j["rpe_delta"] = r.options.rpe_delta;
  j["rpe_convention"] = r.options.rpe_convention;
  j["alignment"] = r.options.alignment;
  j["scale"] = r.origins.size() == 1 ? Json(r.origins[0].scale) : Json(nullptr);  // one scale per origin then
  j["max_diff_s"] = r.options.max_diff_s;
  j["associated_poses"] = r.associated_poses;
  j["estimated_poses"] = r.estimated_poses;
  if (r.completeness) {
    j["completeness"] = r.completeness->ratio;
    j["sequence_frames"] = r.completeness->frames;
    j["sequence_frames_with_gt"] = r.completeness->frames_with_gt;
    j["completeness_poses"] = r.completeness->counted_poses;
  } else {
    j["completeness"] = nullptr;
  }
  Json origins = Json::array();
  for (const OriginEvaluation& o : r.origins) {
    Json e = Json::object();
    e["origin_id"] = o.origin_id;
    e["poses"] = o.poses;
    e["associated_poses"] = o.associated_poses;
    e["completeness_share"] = o.completeness_share >= 0.0 ? Json(o.completeness_share) : Json(nullptr);
    e["ate_rmse_m"] = o.ate_m.rmse;
    e["rpe_trans_rmse_m"] = o.rpe_trans_m.rmse;
    e["rpe_pairs"] = o.rpe_pairs;
    e["scale"] = o.scale;
    origins.push_back(e);
  }
  j["origins"] = origins;
  return Dump(j);
}

}  // namespace mmvo
