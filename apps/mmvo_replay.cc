// mmvo_replay: runs the tracker over a recorded sequence (TUM RGB-D or IndoorMCD folder) and writes
// the trajectory, a per-frame report and a JSON summary. The logic lives in libmmvo (pipeline/).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/pipeline/session.h"

namespace {

constexpr const char* kUsage =
    "usage: mmvo_replay SEQUENCE_DIR [--config NAME|FILE] [--camera FILE|NAME] [--out TRAJ.txt]\n"
    "                   [--json STATS.json] [--frames-report FRAMES.csv] [--max-frames N]\n"
    "                   [--pipelined | --realtime [--speed X] [--read-ahead N]]\n"
    "                   [--log-level trace|debug|info|warn|error] [--no-progress]\n"
    "  --config   pipeline configuration (default: full); names are files in config/\n"
    "  --camera   calibration; default: the sequence's camera.yaml, else the TUM camera of the folder name\n"
    "  --out      TUM trajectory (default: trajectory.txt); the per-frame report defaults to <out>.frames.csv\n"
    "  --pipelined  extract frame k+1 on a second thread while frame k is tracked (same poses as the default\n"
    "             sequential mode, less wall time)\n"
    "  --realtime frames arrive at their recorded timestamps like a live camera; frames still waiting when\n"
    "             the next one arrives are dropped (counted); reports arrival-to-pose latency\n"
    "  --speed    realtime playback speed, > 0 (default 1 = the recorded rate; 0.5 = half as fast)\n"
    "  --read-ahead  realtime: frames the simulated camera decodes before its clock starts and keeps ahead\n"
    "             (default 256, ~1.5 MB each): a live camera does not spend CPU on PNG decoding\n";

struct Args {
  std::string sequence, config = "full", camera, out = "trajectory.txt", json, frames, log_level = "info";
  int max_frames = 0;
  bool progress = true;
  mmvo::ReplayMode mode = mmvo::ReplayMode::kSequential;
  double speed = 1.0;
  int read_ahead = 256;
  bool realtime_flag_given = false;
};

[[noreturn]] void Usage(const std::string& error) {
  std::cerr << "mmvo_replay: " << error << "\n" << kUsage;
  std::exit(2);
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (arg == "--config") {
      a.config = value();
    } else if (arg == "--camera") {
      a.camera = value();
    } else if (arg == "--out") {
      a.out = value();
    } else if (arg == "--json") {
      a.json = value();
    } else if (arg == "--frames-report") {
      a.frames = value();
    } else if (arg == "--log-level") {
      a.log_level = value();
    } else if (arg == "--no-progress") {
      a.progress = false;
    } else if (arg == "--pipelined" || arg == "--realtime") {
      const mmvo::ReplayMode mode = arg == "--realtime" ? mmvo::ReplayMode::kRealtime : mmvo::ReplayMode::kPipelined;
      if (a.mode != mmvo::ReplayMode::kSequential && a.mode != mode) Usage("--pipelined and --realtime exclude each other");
      a.mode = mode;
    } else if (arg == "--speed") {
      const std::string v = value();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(x > 0.0) || !std::isfinite(x)) {
        Usage("--speed must be a number > 0, got '" + v + "'");
      }
      a.speed = x;
      a.realtime_flag_given = true;
    } else if (arg == "--read-ahead") {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 1 || n > 100000) Usage("--read-ahead must be an integer in [1, 100000], got '" + v + "'");
      a.read_ahead = static_cast<int>(n);
      a.realtime_flag_given = true;
    } else if (arg == "--max-frames") {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || n < 0) Usage("--max-frames must be a non-negative integer, got '" + v + "'");
      a.max_frames = static_cast<int>(n);
    } else if (!arg.empty() && arg[0] == '-') {
      Usage("unknown option '" + arg + "'");
    } else if (a.sequence.empty()) {
      a.sequence = arg;
    } else {
      Usage("unexpected argument '" + arg + "'");
    }
  }
  if (a.sequence.empty()) Usage("a SEQUENCE_DIR is required");
  if (a.realtime_flag_given && a.mode != mmvo::ReplayMode::kRealtime) Usage("--speed and --read-ahead apply to --realtime only");
  if (a.frames.empty()) {
    const std::string stem = a.out.size() > 4 && a.out.substr(a.out.size() - 4) == ".txt" ? a.out.substr(0, a.out.size() - 4) : a.out;
    a.frames = stem + ".frames.csv";
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = Parse(argc, argv);
  try {
    mmvo::SetLogLevel(args.log_level);
    mmvo::TrackingSession session = mmvo::OpenTrackingSession(args.sequence, args.config, args.camera);
    const mmvo::PipelineConfig& config = session.config;
    mmvo::Tracker tracker(config.tracker, session.camera);
    mmvo::ReplayOptions options;
    options.trajectory_path = args.out;
    options.frames_path = args.frames;
    options.json_path = args.json;
    options.max_frames = args.max_frames;
    options.progress = args.progress;
    options.stop_on_corrupt = config.dataset.on_corrupt_frame == "stop";
    options.config_name = config.name;
    options.mode = args.mode;
    options.realtime_speed = args.speed;
    options.realtime_read_ahead = args.read_ahead;
    const mmvo::ReplaySummary summary = mmvo::RunReplay(*session.reader, tracker, options);
    std::cout << mmvo::ReplaySummaryText(summary);
    std::cout << "trajectory: " << args.out << "\nper-frame report: " << args.frames << "\n";
    if (!args.json.empty()) std::cout << "summary: " << args.json << "\n";
    return 0;
  } catch (const mmvo::Error& e) {
    std::cerr << "mmvo_replay: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mmvo_replay: internal error: " << e.what() << "\n";
    return 3;
  }
}
