// mmvo_peer: the peer baseline (OpenCV contrib's cv::rgbd odometry, frame to frame) over a recorded
// sequence, with mmvo_replay's reader, camera resolution and outputs, so that scripts/benchmark.sh
// can treat it as one more configuration. The logic lives in libmmvo (baseline/, pipeline/).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "cli.h"
#include "mmvo/baseline/rgbd_odometry.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/io/dataset.h"
#include "mmvo/pipeline/camera_selection.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"

#include <spdlog/spdlog.h>

namespace {

constexpr const char* kUsage =
    "usage: mmvo_peer SEQUENCE_DIR [--method rgbd|icp] [--options FILE] [--camera FILE|NAME] [--out TRAJ.txt]\n"
    "                 [--json STATS.json] [--frames-report FRAMES.csv] [--max-frames N] [--config NAME|FILE]\n"
    "                 [--set dataset.KEY=VALUE]...\n"
    "                 [--log-level trace|debug|info|warn|error] [--no-progress]\n"
    "  --method   rgbd: cv::rgbd::RgbdOdometry; icp: cv::rgbd::RgbdICPOdometry (default: rgbd)\n"
    "  --options  YAML with a top-level `baseline:` map of odometry parameters (--method wins)\n"
    "  --camera   calibration; default: the sequence's camera.yaml, else the TUM camera of the folder name\n"
    "  --out      TUM trajectory (default: trajectory.txt); the per-frame report defaults to <out>.frames.csv\n"
    "  --config   pipeline configuration whose `dataset:` section reads the sequence (default: full_map),\n"
    "             so that the frames are the ones mmvo_replay sees\n";

struct Args : mmvo_cli::ReplayFlags {
  std::string method, options_file;
};

Args Parse(int argc, char** argv) {
  Args a;
  mmvo_cli::ArgCursor c(argc, argv, "mmvo_peer", kUsage);
  while (c.Next()) {
    const std::string& arg = c.arg();
    if (a.Take(c)) continue;
    if (arg == "--method") {
      a.method = c.Value();
      if (a.method != "rgbd" && a.method != "icp") c.Fail("--method must be rgbd or icp, got '" + a.method + "'");
    } else if (arg == "--options") {
      a.options_file = c.Value();
    } else {
      c.Fail("unknown option '" + arg + "'");
    }
  }
  a.Finish(c);
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  try {
    mmvo::SetLogLevel(args.log_level);
    auto log = mmvo::Logger("peer");
    mmvo::RgbdBaselineOptions baseline_options;
    if (!args.options_file.empty()) {
      mmvo::ApplyYamlFile(args.options_file, mmvo::VisitOf(&baseline_options), "baseline");
    }
    if (!args.method.empty()) baseline_options.method = args.method;
    baseline_options.Validate();
    log->info("baseline options:\n{}", mmvo::DumpYaml(mmvo::VisitOf(&baseline_options)));

    // Only the `dataset:` section of the pipeline configuration is used. The reader is opened once
    // to find a calibration shipped with the sequence, then with the camera's depth scale (as
    // OpenTrackingSession does, without its tracker configuration).
    mmvo::PipelineConfig config = mmvo::LoadPipelineConfig(args.config);
    mmvo::ApplyConfigOverrides(args.overrides, &config);
    const mmvo::DatasetOptions dataset = config.dataset;
    const auto probe = mmvo::OpenSequence(args.sequence, dataset, 1.0);
    const std::string camera_file = mmvo::ResolveCameraFile(args.sequence, args.camera, probe.get());
    const mmvo::PinholeCamera camera = mmvo::LoadCamera(camera_file);
    log->info("camera '{}' from {}", camera.options().name, camera_file);
    const auto reader = mmvo::OpenSequence(args.sequence, dataset, camera.depth_scale());

    mmvo::RgbdBaseline baseline(baseline_options, camera);
    const mmvo::ReplayOptions options =
        args.ToReplayOptions(dataset.on_corrupt_frame == "stop", mmvo::BaselineConfigName(baseline_options));
    const mmvo::ReplaySummary summary = mmvo::RunBaselineReplay(*reader, baseline, options);
    std::cout << mmvo::ReplaySummaryText(summary);
    std::cout << "OpenCV odometry failures: " << baseline.failures() << "\n";
    args.PrintOutputs();
    return 0;
  } catch (const mmvo::Error& e) {
    std::cerr << "mmvo_peer: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mmvo_peer: internal error: " << e.what() << "\n";
    return 3;
  }
}
