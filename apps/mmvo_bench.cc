// mmvo_bench: per-stage timing of the tracker on a sequence (extraction per detector, description,
// matching, scoring, motion, total) over N frames after a warm-up, with feature counts per type.
// With --synthetic N it tracks N frames of the built-in synthetic room rendered in-process (no
// files), and --rss-every K samples the process's resident memory to show that it stays bounded.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"
#include "looped_sequence.h"
#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/text_output.h"
#include "mmvo/pipeline/benchmark.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/session.h"
#include "mmvo/synth/synthetic_sequence.h"
#include "mmvo/tracking/tracker.h"
#include "sequence_opener.h"
#include "stop_signal.h"

namespace {

constexpr const char* kUsage =
    "usage: mmvo_bench SEQUENCE_DIR|RECORDING.bag [--config NAME|FILE] [--camera FILE|NAME] [--topics KEY=T,...]\n"
    "                  [--frames N] [--warmup N] [--loops K [--bounce]]\n"
    "       mmvo_bench --synthetic N [--trajectory handheld|planar] [--seed S] [--config NAME|FILE]\n"
    "  common:         [--set KEY=VALUE]... [--rss-every K] [--growth-window N] [--json FILE] [--log-level LEVEL]\n"
    "                  [--no-progress]\n"
    "  --config        pipeline configuration (default: full_map)\n"
    "  --set           overrides one configuration option (dotted KEY, YAML VALUE), as in mmvo_replay\n"
    "  --synthetic N   track N frames of the synthetic room rendered in memory (640x480, sensor noise)\n"
    "  --topics        a rosbag's topics, as in mmvo_replay\n"
    "  --loops K       play the sequence K times in a row (stamps shifted; long runs without rendering)\n"
    "  --bounce        ... forward, backward, forward, ...: one continuous path over the same ground, no jump\n"
    "                  (the map grows as on a long sequence); the frames are decoded once and kept in memory\n"
    "  --rss-every K   sample VmRSS / VmHWM every K tracked frames (and after the first and last)\n"
    "  --growth-window N  the tracker's time without inline BA over the first and the last N measured frames\n"
    "                  (default 1000; the JSON's tracker_without_ba), so that growth over a long run shows\n"
    "  SIGINT / SIGTERM stop at the next frame: the figures so far are printed and written (\"interrupted\": true),\n"
    "  exit status 128 + the signal; a second signal ends it at once\n";

}  // namespace

int main(int argc, char** argv) {
  std::string sequence, config = mmvo::kDefaultConfigName, camera, json, log_level = "warn", trajectory = "handheld";
  std::string topics;
  int synthetic_frames = 0, seed = 1, loops = 1;
  bool bounce = false;
  std::vector<std::string> overrides;
  mmvo::BenchmarkOptions options;
  mmvo_cli::Parser parser("mmvo_bench", kUsage);
  CLI::App& app = parser.app();
  app.add_option("SEQUENCE_DIR", sequence);
  app.add_option("--config", config);
  app.add_option("--set", overrides)->allow_extra_args(false);
  app.add_option("--camera", camera);
  auto* frames_opt = app.add_option("--frames", options.frames)->transform(mmvo_cli::IntegerIn(0, 1000000));
  app.add_option("--warmup", options.warmup_frames)->transform(mmvo_cli::IntegerIn(0, 1000000));
  app.add_option("--synthetic", synthetic_frames)->transform(mmvo_cli::IntegerIn(1, 1000000));
  app.add_option("--trajectory", trajectory)->check(CLI::IsMember({"handheld", "planar"}));
  app.add_option("--seed", seed)->transform(mmvo_cli::IntegerIn(0, 1000000));
  app.add_option("--rss-every", options.rss_every)->transform(mmvo_cli::IntegerIn(0, 1000000));
  app.add_option("--growth-window", options.growth_window)->transform(mmvo_cli::IntegerIn(1, 1000000));
  app.add_option("--json", json);
  app.add_option("--topics", topics);
  app.add_option("--loops", loops)->transform(mmvo_cli::IntegerIn(1, 100000));
  app.add_flag("--bounce", bounce);
  app.add_option("--log-level", log_level);
  app.add_flag("!--no-progress", options.progress);
  parser.Parse(argc, argv);
  mmvo_cli::IgnoreBrokenPipes();
  const bool frames_given = frames_opt->count() > 0;
  const auto Usage = [&](const std::string& error) { parser.Fail(error); };
  if (synthetic_frames > 0) {
    if (!sequence.empty()) Usage("--synthetic and a SEQUENCE_DIR exclude each other");
    if (!camera.empty()) Usage("--camera does not apply to --synthetic (its camera is fixed)");
    if (frames_given) Usage("--frames does not apply to --synthetic (N is the number of frames tracked)");
    if (options.warmup_frames >= synthetic_frames) Usage("--warmup must be less than --synthetic N");
    if (loops != 1) Usage("--loops applies to a SEQUENCE_DIR, not to --synthetic");
    if (bounce) Usage("--bounce applies to a SEQUENCE_DIR, not to --synthetic");
    options.frames = synthetic_frames - options.warmup_frames;
  } else if (sequence.empty()) {
    Usage("a SEQUENCE_DIR or --synthetic N is required");
  }
  try {
    mmvo::SetLogLevel(log_level);
    mmvo::PipelineConfig pipeline;
    mmvo::PinholeCamera cam;
    std::unique_ptr<mmvo::SequenceReader> reader;
    if (synthetic_frames > 0) {
      mmvo::SyntheticOptions synth;
      synth.frames = synthetic_frames;
      synth.seed = seed;
      synth.trajectory.type = trajectory;
      pipeline = mmvo::LoadPipelineConfig(mmvo::FindConfigFile(config));
      mmvo::CheckOutputPaths({{json, "--json"}}, {{mmvo::FindConfigFile(config), "the configuration file"}});
      mmvo::ApplyConfigOverrides(overrides, &pipeline);
      cam = mmvo::SyntheticCamera(synth.depth_scale);
      reader = mmvo::MakeSyntheticSequence(synth);
    } else {
      mmvo::TrackingSession session =
          mmvo::OpenTrackingSession(sequence, config, camera, overrides, mmvo_cli::SequenceOpenerFor(sequence, topics));
      pipeline = session.config;
      cam = session.camera;
      std::vector<mmvo::RolePath> inputs = mmvo_cli::ReplayFlags::SessionInputs(session);
      for (const std::string& f : session.reader->InputFiles()) inputs.push_back({f, "the sequence's input file"});
      mmvo::CheckOutputPaths({{json, "--json"}}, inputs);
      reader = std::move(session.reader);
      if (bounce && loops < 2) Usage("--bounce needs --loops K with K >= 2");
      if (bounce) {
        reader = std::make_unique<mmvo_cli::BouncedSequence>(std::move(reader), loops);
        if (!frames_given) options.frames = std::max(0, reader->NumFrames() - options.warmup_frames);
      } else if (loops > 1) {
        // Every frame of every pass, unless --frames says otherwise.
        if (!frames_given) options.frames = std::max(0, loops * reader->NumFrames() - options.warmup_frames);
        auto first = std::make_shared<std::unique_ptr<mmvo::SequenceReader>>(std::move(reader));
        reader = std::make_unique<mmvo_cli::LoopedSequence>(
            [=]() -> std::unique_ptr<mmvo::SequenceReader> {
              if (*first) return std::move(*first);  // pass 0: the reader already open
              return mmvo::OpenTrackingSession(sequence, config, camera, overrides,
                                               mmvo_cli::SequenceOpenerFor(sequence, topics))
                  .reader;
            },
            loops);
      }
    }
    mmvo::Tracker tracker(pipeline.tracker, cam);
    // Opened before the run: a path that cannot be written fails now, not after it.
    std::optional<mmvo::TextFileOutput> json_out;
    if (!json.empty()) json_out.emplace(json);
    // SIGINT / SIGTERM / SIGHUP: stop at a frame boundary and report what was measured (a soak stopped
    // early still gets its JSON and, under ASan, LeakSanitizer's check at exit).
    options.stop = &mmvo_cli::StopFlag();
    mmvo_cli::InstallStopSignalHandlers();
    mmvo::BenchmarkResult result = mmvo::RunBenchmark(*reader, tracker, options);
    result.config = pipeline.name;
    std::cout << mmvo::BenchmarkText(result);
    if (json_out) json_out->Write(mmvo::BenchmarkJson(result));
    if (result.interrupted) {
      std::cerr << "mmvo_bench: interrupted by signal " << mmvo_cli::StopSignal() << " after " << result.frames
                << " measured frames\n";
      return 128 + mmvo_cli::StopSignal();
    }
    return 0;
  } catch (const mmvo::Error& e) {
    std::cerr << "mmvo_bench: error: " << e.what() << "\n";
    return 2;
  }
}
