#include "mmvo/pipeline/benchmark.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/json.h"
#include "mmvo/core/error.h"
#include "mmvo/pipeline/imu_feed.h"
#include "mmvo/pipeline/progress.h"
#include "pipeline/stage_json.h"

namespace mmvo {

namespace {

// The value of a "Key:   1234 kB" line in /proc status text, in MiB; false if the key is absent.
bool StatusKb(const std::string& text, const std::string& key, const std::string& source, double* mb) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.compare(0, key.size() + 1, key + ":") != 0) continue;
    std::istringstream fields(line.substr(key.size() + 1));
    double kb = -1.0;
    std::string unit;
    if (!(fields >> kb >> unit) || kb < 0.0 || unit != "kB") {
      throw IoError(source, number, "malformed " + key + " line '" + line + "' (expected '<n> kB')");
    }
    *mb = kb / 1024.0;
    return true;
  }
  return false;
}

}  // namespace

MemoryUsage ParseProcStatus(const std::string& text, const std::string& source) {
  MemoryUsage u;
  if (!StatusKb(text, "VmRSS", source, &u.rss_mb)) throw IoError(source, 0, "no VmRSS line");
  if (!StatusKb(text, "VmHWM", source, &u.hwm_mb)) throw IoError(source, 0, "no VmHWM line");
  return u;
}

MemoryUsage CurrentMemoryUsage() {
  const std::string path = "/proc/self/status";
  std::ifstream in(path);
  if (!in) throw IoError(path, 0, "cannot open (memory sampling needs Linux /proc)");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseProcStatus(text.str(), path);
}

BenchmarkResult RunBenchmark(SequenceReader& reader, Tracker& tracker, const BenchmarkOptions& options) {
  BenchmarkResult result;
  result.sequence = reader.Name();
  result.growth_window = options.growth_window;
  const int total = options.warmup_frames + options.frames;
  ProgressReporter progress("bench", std::min(total, reader.NumFrames()), stderr, options.progress);
  const Stopwatch wall;
  auto sample = [&](int done) {
    if (!result.memory.empty() && result.memory.back().frame == done) return;
    result.memory.push_back({done, wall.ElapsedMs() / 1000.0, CurrentMemoryUsage()});
  };
  RgbdFrame frame;
  ImuFeed imu(reader.Imu());
  int done = 0;
  while (done < total) {
    if (options.stop != nullptr && options.stop->load()) {
      result.interrupted = true;
      break;
    }
    const ReadResult read = reader.Next(&frame);
    if (read.status == ReadStatus::kEnd) break;
    if (read.status == ReadStatus::kCorrupt) continue;
    imu.Until(frame.timestamp_s, tracker);
    FrameResult r = tracker.Track(frame);
    tracker.FinishFrame(&r);
    ++done;
    progress.Update(done);
    if (options.rss_every > 0 && (done == 1 || done % options.rss_every == 0)) sample(done);
    if (done <= options.warmup_frames) continue;
    ++result.frames;
    for (const auto& kv : r.stage_ms) result.timings.Add(kv.first, kv.second);
    const auto total_it = r.stage_ms.find("total"), ba_it = r.stage_ms.find("ba");
    result.tracker_ms.push_back((total_it != r.stage_ms.end() ? total_it->second : 0.0) -
                                (ba_it != r.stage_ms.end() ? ba_it->second : 0.0));
    for (const auto& kv : r.features_by_detector) result.features[kv.first].Add("count", kv.second);
  }
  if (options.rss_every > 0 && done > 0) sample(done);
  progress.Finish();
  result.wall_s = wall.ElapsedMs() / 1000.0;
  return result;
}

namespace {

// Mean and p95 of `v` over [begin, end).
TimingSummary WindowSummary(const std::vector<double>& v, size_t begin, size_t end) {
  StageTimings t;
  for (size_t i = begin; i < end; ++i) t.Add("w", v[i]);
  return t.Summary("w");
}

}  // namespace

GrowthWindows TrackerGrowth(const BenchmarkResult& b) {
  GrowthWindows g;
  const size_t n = b.tracker_ms.size();
  g.window = static_cast<int>(std::min<size_t>(n, static_cast<size_t>(std::max(1, b.growth_window))));
  if (n == 0) return g;
  g.first = WindowSummary(b.tracker_ms, 0, static_cast<size_t>(g.window));
  g.last = WindowSummary(b.tracker_ms, n - static_cast<size_t>(g.window), n);
  g.all = WindowSummary(b.tracker_ms, 0, n);
  return g;
}

std::string BenchmarkJson(const BenchmarkResult& b) {
  Json j = Json::object();
  j["sequence"] = b.sequence;
  j["config"] = b.config;
  j["frames"] = b.frames;
  j["wall_s"] = b.wall_s;
  j["interrupted"] = b.interrupted;
  j["stages"] = StagesJson(b.timings);
  Json features = Json::object();
  for (const auto& kv : b.features) {
    const TimingSummary s = kv.second.Summary("count");
    features[kv.first] = Json{{"mean", s.mean_ms}, {"p50", s.p50_ms}, {"max", s.max_ms}};
  }
  j["features"] = features;
  if (!b.tracker_ms.empty()) {
    const GrowthWindows g = TrackerGrowth(b);
    const auto Summary = [](const TimingSummary& t) { return Json{{"mean_ms", t.mean_ms}, {"p95_ms", t.p95_ms}}; };
    j["tracker_without_ba"] =
        Json{{"window", g.window}, {"all", Summary(g.all)}, {"first", Summary(g.first)}, {"last", Summary(g.last)}};
  }
  if (!b.memory.empty()) {
    double peak = 0.0;
    Json samples = Json::array();
    for (const MemorySample& m : b.memory) {
      peak = std::max(peak, m.usage.hwm_mb);
      samples.push_back(
          Json{{"frame", m.frame}, {"elapsed_s", m.elapsed_s}, {"rss_mb", m.usage.rss_mb}, {"hwm_mb", m.usage.hwm_mb}});
    }
    j["memory"] = Json{{"peak_rss_mb", peak}, {"samples", samples}};
  }
  return Dump(j);
}

std::string BenchmarkText(const BenchmarkResult& b) {
  std::ostringstream os;
  os << b.sequence << ", config " << b.config << ": " << b.frames << " frames measured\n";
  char line[160];
  std::snprintf(line, sizeof(line), "%-24s %9s %9s %9s %9s\n", "stage [ms]", "mean", "p50", "p95", "max");
  os << line;
  for (const auto& stage : b.timings.Stages()) {
    const TimingSummary t = b.timings.Summary(stage);
    std::snprintf(line, sizeof(line), "%-24s %9.2f %9.2f %9.2f %9.2f\n", stage.c_str(), t.mean_ms, t.p50_ms, t.p95_ms,
                  t.max_ms);
    os << line;
  }
  for (const auto& kv : b.features) {
    const TimingSummary s = kv.second.Summary("count");
    std::snprintf(line, sizeof(line), "features %-15s %9.1f (max %.0f)\n", kv.first.c_str(), s.mean_ms, s.max_ms);
    os << line;
  }
  if (!b.tracker_ms.empty()) {
    const GrowthWindows g = TrackerGrowth(b);
    std::snprintf(line, sizeof(line),
                  "tracker without BA: mean %.2f p95 %.2f; first %d frames %.2f / %.2f, last %d %.2f / %.2f\n",
                  g.all.mean_ms, g.all.p95_ms, g.window, g.first.mean_ms, g.first.p95_ms, g.window, g.last.mean_ms,
                  g.last.p95_ms);
    os << line;
  }
  for (const MemorySample& m : b.memory) {
    std::snprintf(line, sizeof(line), "memory after %6d frames (%7.1f s): RSS %7.1f MiB, peak %7.1f MiB\n", m.frame,
                  m.elapsed_s, m.usage.rss_mb, m.usage.hwm_mb);
    os << line;
  }
  std::snprintf(line, sizeof(line), "wall %.1f s\n", b.wall_s);
  os << line;
  if (b.interrupted) os << "interrupted: the figures are those of the frames above\n";
  return os.str();
}

}  // namespace mmvo
