// mmvo_peer: the peer baseline (OpenCV contrib's cv::rgbd odometry, frame to frame) over a recorded
// sequence, with mmvo_replay's reader, camera resolution and outputs, so that scripts/benchmark.sh
// can treat it as one more configuration. The logic lives in libmmvo (baseline/, pipeline/).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "cli.h"
#include "stop_signal.h"
#include "sequence_opener.h"
#include "mmvo/baseline/rgbd_odometry.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/io/dataset.h"
#include "mmvo/pipeline/camera_selection.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/pipeline/session.h"

#include <spdlog/spdlog.h>

namespace {

constexpr const char* kUsage =
    "usage: mmvo_peer SEQUENCE_DIR|RECORDING.bag [--method rgbd|icp] [--options FILE] [--camera FILE|NAME]\n"
    "                 [--topics KEY=T,...] [--out TRAJ.txt] [--json STATS.json] [--frames-report FRAMES.csv]\n"
    "                 [--max-frames N] [--config NAME|FILE] [--set dataset.KEY=VALUE]...\n"
    "                 [--pipelined | --realtime [--speed X] [--read-ahead N]]\n"
    "                 [--log-level trace|debug|info|warn|error] [--no-progress]\n"
    "  --method   rgbd: cv::rgbd::RgbdOdometry; icp: cv::rgbd::RgbdICPOdometry (default: rgbd)\n"
    "  --options  YAML with a top-level `baseline:` map of odometry parameters (--method wins)\n"
    "  --camera   calibration; default: the sequence's camera.yaml, else the TUM camera of the folder name\n"
    "  --out      TUM trajectory (default: trajectory.txt); the per-frame report defaults to <out>.frames.csv\n"
    "  --config   pipeline configuration whose `dataset:` section reads the sequence (default: full_map),\n"
    "             so that the frames are the ones mmvo_replay sees\n"
    "  --topics, --pipelined, --realtime, --speed, --read-ahead: as in mmvo_replay (the same replay loop)\n";

struct Args : mmvo_cli::ReplayFlags {
  std::string method, options_file;
};

Args Parse(int argc, char** argv) {
  Args a;
  mmvo_cli::Parser parser("mmvo_peer", kUsage);
  CLI::App& app = parser.app();
  a.Add(app);
  app.add_option("--method", a.method)->check(CLI::IsMember({"rgbd", "icp"}));
  app.add_option("--options", a.options_file);
  parser.Parse(argc, argv);
  a.Finish(parser);
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  mmvo_cli::IgnoreBrokenPipes();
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

    // The pipeline configuration's `dataset:` section reads the sequence and the camera is resolved
    // as for mmvo_replay (a rosbag's camera_info included); the tracker options are not used.
    mmvo::TrackingSession session = mmvo::OpenTrackingSession(args.sequence, args.config, args.camera, args.overrides,
                                                              mmvo_cli::SequenceOpenerFor(args.sequence, args.topics));
    const mmvo::DatasetOptions& dataset = session.config.dataset;
    const mmvo::PinholeCamera& camera = session.camera;
    const auto& reader = session.reader;

    mmvo::RgbdBaseline baseline(baseline_options, camera);
    mmvo::ReplayOptions options =
        args.ToReplayOptions(dataset.on_corrupt_frame == "stop", mmvo::BaselineConfigName(baseline_options));
    options.tool = "mmvo_peer";
    options.inputs = mmvo_cli::ReplayFlags::SessionInputs(session);
    if (!args.options_file.empty()) options.inputs.push_back({args.options_file, "the --options file"});
    const mmvo::ReplaySummary summary = mmvo::RunReplay(*reader, baseline, options);
    std::cout << mmvo::ReplaySummaryText(summary);
    std::cout << "OpenCV odometry failures: " << baseline.failures() << "\n";
    args.PrintOutputs();
    return mmvo_cli::NothingTracked("mmvo_peer", summary) ? 1 : 0;
  } catch (const mmvo::Error& e) {
    std::cerr << "mmvo_peer: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mmvo_peer: internal error: " << e.what() << "\n";
    return 3;
  }
}
