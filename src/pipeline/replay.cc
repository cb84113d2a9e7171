#include "mmvo/pipeline/replay.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include "core/json.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/text_output.h"
#include "mmvo/pipeline/imu_feed.h"
#include "mmvo/pipeline/progress.h"
#include "pipeline/depth_check.h"
#include "pipeline/frame_loop.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/replay_outputs.h"
#include "pipeline/stage_json.h"

namespace mmvo {

namespace {

constexpr const char* kKeyframesHeader =
    "# keyframe poses at the end of the run (T_origin_kf; '# origin N' starts an origin)\n"
    "# timestamp tx ty tz qx qy qz qw\n";

// The keyframes file whole: it is written once, at the end, through a temporary (TextFileOutput).
std::string KeyframesText(const std::vector<KeyframePose>& keyframes) {
  std::string text = kKeyframesHeader;
  OriginMarker marker;
  for (const KeyframePose& k : keyframes)
    text += marker.Next(k.origin_id) + FormatTumLine({k.timestamp_s, k.T_origin_kf}) + "\n";
  return text;
}

double MapMatchesMean(const ReplaySummary& s) {
  if (s.map_matches.empty()) return 0.0;
  return std::accumulate(s.map_matches.begin(), s.map_matches.end(), 0.0) / s.map_matches.size();
}

void WriteJsonIfWanted(std::optional<TextFileOutput>& json, const ReplaySummary& summary) {
  if (json) json->Write(ReplaySummaryJson(summary));
}

}  // namespace

const char* ToString(ReplayMode mode) {
  switch (mode) {
    case ReplayMode::kSequential:
      return "sequential";
    case ReplayMode::kPipelined:
      return "pipelined";
    case ReplayMode::kRealtime:
      return "realtime";
  }
  return "?";
}

ReplayMode ParseReplayMode(const std::string& name) {
  for (ReplayMode m : {ReplayMode::kSequential, ReplayMode::kPipelined, ReplayMode::kRealtime}) {
    if (name == ToString(m)) return m;
  }
  throw ConfigError("replay.mode: unknown mode '" + name + "' (sequential, pipelined, realtime)");
}

std::vector<RolePath> ReplayOptions::Outputs() const {
  return {{trajectory_path, "--out"},
          {frames_path, "--frames-report"},
          {json_path, "--json"},
          {keyframes_path, "--keyframes-out"},
          {links_path, "--links-out"}};
}

void ReplayOptions::Validate() const {
  if (trajectory_path.empty()) throw ConfigError("replay: a trajectory output path is required");
  if (max_frames < 0) throw ConfigError("replay.max_frames: must be >= 0, got " + std::to_string(max_frames));
  if (!(realtime_speed >= kMinRealtimeSpeed && realtime_speed <= kMaxRealtimeSpeed)) {
    std::ostringstream os;
    os << "replay.realtime_speed: must be in [" << kMinRealtimeSpeed << ", " << kMaxRealtimeSpeed << "], got "
       << realtime_speed;
    throw ConfigError(os.str());
  }
  if (realtime_read_ahead < 1) {
    throw ConfigError("replay.realtime_read_ahead: must be >= 1, got " + std::to_string(realtime_read_ahead));
  }
  if (realtime_decoder_nice < 0 || realtime_decoder_nice > 19) {
    throw ConfigError("replay.realtime_decoder_nice: must be in [0, 19], got " + std::to_string(realtime_decoder_nice));
  }
}

ReplaySummary RunReplay(SequenceReader& reader, FrameProcessor& tracker, const ReplayOptions& options) {
  // `tracker`: MMVO's Tracker or a peer (FrameProcessor).
  options.Validate();
  auto log = Logger("replay");
  ReplaySummary summary;
  summary.sequence = reader.Name();
  summary.config = options.config_name;
  summary.mode = ToString(options.mode);
  summary.sequence_frames = reader.NumFrames();
  const int total = options.max_frames > 0 ? std::min(options.max_frames, reader.NumFrames()) : reader.NumFrames();

  // No output may replace an input or another output: checked before anything is opened.
  std::vector<RolePath> inputs = options.inputs;
  for (const std::string& f : reader.InputFiles()) inputs.push_back({f, "the sequence's input file"});
  CheckOutputPaths(options.Outputs(), inputs);
  // Every output is opened before the first frame: a path that cannot be written fails now.
  std::optional<TextFileOutput> json;
  if (!options.json_path.empty()) json.emplace(options.json_path);
  std::optional<TextFileOutput> keyframes_out;
  if (!options.keyframes_path.empty()) keyframes_out.emplace(options.keyframes_path);
  // The header does not name the mode: the trajectories of the modes compare byte for byte.
  ReplayOutputs outputs(options.trajectory_path, options.frames_path, options.links_path,
                        options.tool + " " + reader.Name() + " config=" + options.config_name +
                            " (T_origin_cam; '# origin N' starts a coordinate origin)");
  ProgressReporter progress(options.tool.rfind("mmvo_", 0) == 0 ? options.tool.substr(5) : options.tool, total, stderr,
                            options.progress);
  Stopwatch wall;  // in realtime mode it includes the camera's read-ahead before its clock starts
  // Only the sequential mode may spend a frame's time on the local map's bundle adjustment.
  tracker.SetConcurrentMapping(options.mode != ReplayMode::kSequential);
  tracker.SetRealtime(options.mode == ReplayMode::kRealtime);
  // Declared after `outputs`: on an error its threads are joined before the outputs close.
  std::unique_ptr<FrameSource> source = MakeFrameSource(options, reader, tracker, total);
  ImuFeed imu(reader.Imu());
  FrameLoopHooks hooks;
  hooks.imu = [&](double t_s, FrameProcessor& p) { imu.Until(t_s, p); };
  hooks.on_item = [&](const ReplayItem& item, const FrameResult* r, const ReplaySummary& so_far) {
    char extra[96] = "";
    if (r != nullptr) {
      outputs.Write(*r);
      std::snprintf(extra, sizeof(extra), "%s, origin %d, %d inliers", ToString(r->state), r->origin_id,
                    r->num_inliers);
    } else if (item.kind == ReplayItem::Kind::kCorrupt) {
      outputs.NoteCorrupt(item.position, item.timestamp_s, item.error);
    } else {
      outputs.NoteDropped(item.position, item.timestamp_s);
      std::snprintf(extra, sizeof(extra), "%d dropped", so_far.dropped_frames);
    }
    progress.Update(item.position + 1, extra);
  };
  std::string corrupt;
  if (RunFrameLoop(*source, tracker, options.stop_on_corrupt, options.stop, hooks, &summary, &corrupt) ==
      LoopEnd::kCorruptStop) {
    source.reset();
    summary.wall_s = wall.ElapsedMs() / 1000.0;
    WriteJsonIfWanted(json, summary);
    throw FrameError(corrupt + " (stopping: dataset.on_corrupt_frame is 'stop')");
  }
  summary.late_arrivals = source->LateArrivals();
  if (summary.late_arrivals > 0) {
    log->warn(
        "realtime: {} frame(s) were decoded only after their arrival time (up to {:.1f} ms late): the "
        "replay machine, not the pipeline, was behind; they arrived when ready",
        summary.late_arrivals, source->MaxLateMs());
  }
  source.reset();
  progress.Finish();
  summary.wall_s = wall.ElapsedMs() / 1000.0;
  if (summary.dropped_frames > 0) {
    log->info("realtime: {} of {} frames dropped (the pipeline was still busy when a newer frame arrived)",
              summary.dropped_frames, summary.frames + summary.dropped_frames);
  }
  summary.imu = tracker.Imu();
  if (!summary.depth_problem.empty()) log->warn("{}", summary.depth_problem);
  if (keyframes_out) {
    tracker.FinishMapping();
    keyframes_out->Write(KeyframesText(tracker.KeyframePoses()));
  }
  WriteJsonIfWanted(json, summary);
  return summary;
}

std::string ReplaySummaryJson(const ReplaySummary& s) {
  Json j = Json::object();
  j["sequence"] = s.sequence;
  j["config"] = s.config;
  j["mode"] = s.mode;
  j["interrupted"] = s.interrupted;
  j["frames"] = s.frames;
  j["sequence_frames"] = s.sequence_frames;
  j["tracked_frames"] = s.tracked_frames;
  j["predicted_frames"] = s.predicted_frames;
  j["lost_frames"] = s.lost_frames;
  j["lost_events"] = s.lost_events;
  j["origins"] = s.origins;
  Json links = Json::array();
  for (const OriginLink& l : s.links) {
    const Quat q(l.T_to_from.rotation());
    const Vec3 t = l.T_to_from.translation();
    links.push_back(Json{{"from_origin", l.from_origin},
                         {"to_origin", l.to_origin},
                         {"frame", l.frame_index},
                         {"timestamp", l.timestamp_s},
                         {"keyframe", l.keyframe_index},
                         {"inliers", l.inliers},
                         {"t", Json::array({t.x(), t.y(), t.z()})},
                         {"q_xyzw", Json::array({q.x(), q.y(), q.z(), q.w()})},
                         {"sigma_m", std::sqrt(l.covariance.topLeftCorner<3, 3>().trace())},
                         {"sigma_deg", RadToDeg(std::sqrt(l.covariance.bottomRightCorner<3, 3>().trace()))}});
  }
  j["links"] = links;
  j["reloc"] = Json{{"attempts", s.reloc_attempts},
                    {"successes", s.relocalisations},
                    {"database_keyframes", s.reloc_database_keyframes},
                    {"database_mb", s.reloc_database_mb}};
  j["keyframes"] = s.keyframes;
  j["corrupt_frames"] = s.corrupt_frames;
  j["dropped_frames"] = s.dropped_frames;
  j["late_arrivals"] = s.late_arrivals;
  j["wall_s"] = s.wall_s;
  // Arrival to pose; arrival is the scheduled one in realtime mode, the end of reading otherwise.
  const TimingSummary latency = s.latency.Summary("latency");
  j["latency"] = Json{{"mean_ms", latency.mean_ms}, {"p95_ms", latency.p95_ms}, {"max_ms", latency.max_ms}};
  if (s.HasMap()) {
    const TimingSummary ba = s.ba.Summary("ba_solve");
    j["map"] = Json{
        {"matches_mean", MapMatchesMean(s)},
        {"matches_min", s.map_matches.empty() ? 0.0 : *std::min_element(s.map_matches.begin(), s.map_matches.end())},
        {"ba_runs", ba.count},
        {"ba_mean_ms", ba.mean_ms},
        {"ba_p95_ms", ba.p95_ms},
        {"ba_max_ms", ba.max_ms},
        {"ba_cpu_s", s.ba_cpu_ms / 1000.0},
        {"reuse_anchors", s.map_anchors}};
  }
  const ImuStatus& imu = s.imu;
  const auto vec = [](const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); };
  Json i = Json::object();
  i["used"] = imu.used;
  i["samples"] = imu.samples.accepted + imu.samples.accel_only;
  i["rejected"] = imu.samples.Rejected();
  i["gaps"] = imu.samples.gaps;
  i["prior_frames"] = s.imu_prior_frames;
  i["predicted_frames"] = imu.predicted_frames;
  i["gyro_bias"] = vec(imu.gyro_bias);
  i["accel_bias"] = vec(imu.accel_bias);
  i["gravity_in_origin"] = imu.gravity_known ? vec(imu.gravity_in_origin) : Json(nullptr);
  i["init_time_s"] = imu.init_time_s;
  i["dropped"] = imu.dropped;  // the cross-checks against vision dropped it (imu_consistency.h)
  if (imu.dropped) i["dropped_reason"] = imu.dropped_reason;
  j["imu"] = i;
  j["depth"] = Json{{"frames", s.depth_frames}, {"valid_frames", s.depth_valid_frames}};
  if (!s.depth_problem.empty()) j["depth"]["problem"] = s.depth_problem;
  Json runs = Json::object();
  for (const auto& [stage, n] : s.stage_runs) runs[stage] = n;
  j["composition"] = Json{{"runs", runs},
                          {"budget_frames", s.budget_frames},
                          {"budget_ms_mean", s.budget_frames > 0 ? s.budget_ms_sum / s.budget_frames : 0.0},
                          {"feature_scale_mean", s.budget_frames > 0 ? s.feature_scale_sum / s.budget_frames : 1.0}};
  j["stages"] = StagesJson(s.timings);
  return Dump(j);
}

std::string ReplaySummaryText(const ReplaySummary& s) {
  std::ostringstream os;
  const TimingSummary t = s.timings.Summary("total");
  os << "sequence " << s.sequence << ", config " << s.config << ", " << s.mode << ": " << s.frames << " frames — "
     << s.tracked_frames << " tracked, " << s.predicted_frames << " predicted, " << s.lost_frames << " lost; "
     << s.lost_events << " loss-of-tracking events, " << s.relocalisations << " relocalised (" << s.reloc_attempts
     << " attempts), " << s.links.size() << " origin link(s), " << s.origins << " origin(s), " << s.keyframes
     << " keyframes, " << s.corrupt_frames << " corrupt frames skipped, " << s.dropped_frames << " dropped";
  if (s.late_arrivals > 0) os << " (" << s.late_arrivals << " late arrivals)";
  if (s.interrupted) os << " — interrupted";
  os << "\n";
  char buf[160];
  std::snprintf(buf, sizeof(buf), "time per frame: mean %.1f ms, p95 %.1f ms, max %.1f ms (wall %.1f s)\n", t.mean_ms,
                t.p95_ms, t.max_ms, s.wall_s);
  os << buf;
  const TimingSummary pose = s.timings.Summary("pose");
  if (pose.count > 0 && pose.mean_ms < t.mean_ms) {
    // A keyframe's map insertion (and an inline BA) follow its pose: "time per frame" has them.
    std::snprintf(buf, sizeof(buf), "time to pose: mean %.1f ms, p95 %.1f ms, max %.1f ms\n", pose.mean_ms, pose.p95_ms,
                  pose.max_ms);
    os << buf;
  }
  const TimingSummary l = s.latency.Summary("latency");
  std::snprintf(buf, sizeof(buf), "latency (arrival to pose): mean %.1f ms, p95 %.1f ms, max %.1f ms\n", l.mean_ms,
                l.p95_ms, l.max_ms);
  os << buf;
  if (s.HasMap()) {
    const TimingSummary ba = s.ba.Summary("ba_solve");
    std::snprintf(buf, sizeof(buf),
                  "local map: %.0f landmark matches per frame; %d bundle adjustments, mean %.1f ms, p95 %.1f ms, "
                  "%.1f s of CPU\n",
                  MapMatchesMean(s), ba.count, ba.mean_ms, ba.p95_ms, s.ba_cpu_ms / 1000.0);
    os << buf;
  }
  if (s.budget_frames > 0) {
    os << "composition under a budget of " << std::fixed << std::setprecision(1) << s.budget_ms_sum / s.budget_frames
       << " ms (mean), feature scale " << std::setprecision(2) << s.feature_scale_sum / s.budget_frames << ":";
    for (const auto& [stage, n] : s.stage_runs) os << " " << stage << " " << n;
    os << " of " << s.frames << " frames\n";
    os.unsetf(std::ios::floatfield);
  }
  if (!s.depth_problem.empty()) os << "depth: " << s.depth_problem << "\n";
  if (s.imu.dropped) os << "imu: dropped: " << s.imu.dropped_reason << "\n";
  if (s.imu.used) {
    std::snprintf(buf, sizeof(buf),
                  "imu: prior on %d frames, %d predicted by it alone; gyro bias (%.4f, %.4f, %.4f) rad/s%s\n",
                  s.imu_prior_frames, s.imu.predicted_frames, s.imu.gyro_bias.x(), s.imu.gyro_bias.y(),
                  s.imu.gyro_bias.z(), s.imu.gravity_known ? ", gravity known" : "");
    os << buf;
  }
  return os.str();
}

}  // namespace mmvo
