// mmvo_replay: runs the tracker over a recorded sequence (TUM RGB-D or IndoorMCD folder, rosbag) and writes
// the trajectory, a per-frame report and a JSON summary. The logic lives in libmmvo (pipeline/).
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <string>

#include "cli.h"
#include "mmvo/tracking/tracker.h"
#include "replay_tool.h"

namespace {

constexpr const char* kUsage =
    "usage: mmvo_replay SEQUENCE_DIR|RECORDING.bag [--config NAME|FILE] [--set KEY=VALUE]... [--camera FILE|NAME]\n"
    "                   [--topics color=T,depth=T,info=T,imu=T] [--out TRAJ.txt]\n"
    "                   [--json STATS.json] [--frames-report FRAMES.csv] [--max-frames N]\n"
    "                   [--keyframes-out KEYFRAMES.txt] [--links-out LINKS.txt]\n"
    "                   [--pipelined | --realtime [--speed X] [--read-ahead N] [--decoder-nice N]]\n"
    "                   [--log-level trace|debug|info|warn|error] [--no-progress] [--opencv-threads N]\n"
    "  --config   pipeline configuration (default: full_map); names are files in config/\n"
    "  --set      overrides one option of the configuration, KEY a dotted path and VALUE in YAML syntax\n"
    "             (e.g. --set tracker.cme.mode=sequential --set tracker.features.detectors=[orb,gftt])\n"
    "  --camera   calibration; default: the sequence's camera.yaml, else the TUM camera of the folder name;\n"
    "             for a rosbag its camera_info\n"
    "  --topics   rosbag topics (defaults: the RealSense driver's, color=/camera/color/image_raw,\n"
    "             depth=/camera/aligned_depth_to_color/image_raw, info=/camera/color/camera_info, imu=/camera/imu;\n"
    "             also gyro=T,accel=T for separate IMU streams and gt=T for geometry_msgs/PoseStamped ground truth)\n"
    "  --out      TUM trajectory (default: trajectory.txt); the per-frame report defaults to <out>.frames.csv\n"
    "  --keyframes-out  keyframe poses at the end of the run (TUM format), refined by the local map's bundle\n"
    "             adjustment when the configuration has one (full_map)\n"
    "  --links-out  links between coordinate origins as they are found (tracker.reloc): a keyframe of a newer\n"
    "             origin B relocalised in an older origin A gives T_A_B and its covariance, a line each\n"
    "  --pipelined  extract frame k+1 on a second thread while frame k is tracked (same poses as the default\n"
    "             sequential mode, less wall time; with a local map its bundle adjustment runs on its own thread,\n"
    "             so the poses then differ)\n"
    "  --realtime frames arrive at their recorded timestamps like a live camera; frames still waiting when\n"
    "             the next one arrives are dropped (counted); reports arrival-to-pose latency\n"
    "  --speed    realtime playback speed in [0.01, 100] (default 1 = the recorded rate; 0.5 = half as fast)\n"
    "  --read-ahead  realtime: frames the simulated camera decodes before its clock starts and keeps ahead\n"
    "             (default 256, ~1.5 MB each): a live camera does not spend CPU on PNG decoding\n"
    "  --decoder-nice  realtime: niceness (0-19, default 19) of the simulated camera's decoder thread, so that\n"
    "             decoding PNG files takes only the CPU the pipeline leaves (a live camera delivers decoded images)\n"
    "  --opencv-threads  worker threads of OpenCV's parallel loops (0: none, OpenCV runs serially; default:\n"
    "             OpenCV's choice, one per core); the extractor's concurrent jobs have their own threads\n"
    "             (tracker.features.parallel)\n";

struct Args : mmvo_cli::ReplayFlags {
  std::string keyframes;
  std::string links;
  int opencv_threads = -1;  // -1: OpenCV's default
};

Args Parse(int argc, char** argv) {
  Args a;
  mmvo_cli::Parser parser("mmvo_replay", kUsage);
  CLI::App& app = parser.app();
  a.Add(app);
  app.add_option("--keyframes-out", a.keyframes);
  app.add_option("--links-out", a.links);
  app.add_option("--opencv-threads", a.opencv_threads)->transform(mmvo_cli::IntegerIn(0, 1024));
  parser.Parse(argc, argv);
  a.Finish(parser);
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  mmvo_cli::IgnoreBrokenPipes();  // before the first log line: a closed log pipe must not kill the run
  const Args args = Parse(argc, argv);
  mmvo_cli::ReplayTool tool;
  tool.name = "mmvo_replay";
  tool.prepare = [&] {
    if (args.opencv_threads >= 0) cv::setNumThreads(args.opencv_threads);
  };
  tool.make = [&](const mmvo::TrackingSession& session, mmvo::ReplayOptions* options) {
    // The summary names the configuration as run: overrides are part of its name.
    options->config_name = session.config.name;
    for (const std::string& o : args.overrides) options->config_name += " --set " + o;
    options->keyframes_path = args.keyframes;
    options->links_path = args.links;
    return std::make_unique<mmvo::Tracker>(session.config.tracker, session.camera);
  };
  return mmvo_cli::RunReplayTool(args, tool);
}
