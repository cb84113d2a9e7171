// mmvo_peer: the peer baseline (OpenCV contrib's cv::rgbd odometry, frame to frame) over a recorded
// sequence, with mmvo_replay's reader, camera resolution and outputs, so that scripts/benchmark.sh
// can treat it as one more configuration. The logic lives in libmmvo (baseline/, pipeline/).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "cli.h"
#include "mmvo/baseline/rgbd_odometry.h"
#include "mmvo/config/yaml_options.h"
#include "replay_tool.h"

namespace {

constexpr const char* kUsage =
    "usage: mmvo_peer SEQUENCE_DIR|RECORDING.bag [--method rgbd|icp] [--options FILE] [--camera FILE|NAME]\n"
    "                 [--topics KEY=T,...] [--out TRAJ.txt] [--json STATS.json] [--frames-report FRAMES.csv]\n"
    "                 [--max-frames N] [--config NAME|FILE] [--set dataset.KEY=VALUE]...\n"
    "                 [--pipelined | --realtime [--speed X] [--read-ahead N] [--decoder-nice N]]\n"
    "                 [--log-level trace|debug|info|warn|error] [--no-progress]\n"
    "  --method   rgbd: cv::rgbd::RgbdOdometry; icp: cv::rgbd::RgbdICPOdometry (default: rgbd)\n"
    "  --options  YAML with a top-level `baseline:` map of odometry parameters (--method wins)\n"
    "  --camera   calibration; default: the sequence's camera.yaml, else the TUM camera of the folder name\n"
    "  --out      TUM trajectory (default: trajectory.txt); the per-frame report defaults to <out>.frames.csv\n"
    "  --config   pipeline configuration whose `dataset:` section reads the sequence (default: full_map),\n"
    "             so that the frames are the ones mmvo_replay sees\n"
    "  --topics, --pipelined, --realtime, --speed, --read-ahead, --decoder-nice: as in mmvo_replay (the same replay "
    "loop)\n";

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
  mmvo_cli::IgnoreBrokenPipes();  // before the first log line: a closed log pipe must not kill the run
  const Args args = Parse(argc, argv);
  mmvo_cli::ReplayTool tool;
  tool.name = "mmvo_peer";
  // The pipeline configuration's `dataset:` section reads the sequence and the camera is resolved
  // as for mmvo_replay (a rosbag's camera_info included); the tracker options are not used.
  mmvo::RgbdBaselineOptions baseline_options;
  tool.prepare = [&] {
    if (!args.options_file.empty()) {
      mmvo::ApplyYamlFile(args.options_file, mmvo::VisitOf(&baseline_options), "baseline");
    }
    if (!args.method.empty()) baseline_options.method = args.method;
    baseline_options.Validate();
    mmvo::Logger("peer")->info("baseline options:\n{}", mmvo::DumpYaml(mmvo::VisitOf(&baseline_options)));
  };
  tool.make = [&](const mmvo::TrackingSession& session, mmvo::ReplayOptions* options) {
    if (!args.options_file.empty()) options->inputs.push_back({args.options_file, "the --options file"});
    options->config_name = mmvo::BaselineConfigName(baseline_options);
    return std::make_unique<mmvo::RgbdBaseline>(baseline_options, session.camera);
  };
  tool.report = [](const mmvo::FrameProcessor& processor) {
    std::cout << "OpenCV odometry failures: " << static_cast<const mmvo::RgbdBaseline&>(processor).failures() << "\n";
  };
  return mmvo_cli::RunReplayTool(args, tool);
}
