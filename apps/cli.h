// Command-line helpers shared by the apps (not part of libmmvo): CLI11 (libcli11-dev) parses,
// the tools keep their own usage texts and exit codes (0 after --help, 2 for a bad command line,
// with `<tool>: <what is wrong>` and the usage on stderr), and the flags of every tool that replays
// a sequence into a trajectory, a per-frame report and a JSON summary (mmvo_replay, mmvo_peer).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/pipeline/session.h"

namespace mmvo_cli {

// A CLI11 app whose --help prints `usage` and whose errors name the tool.
class Parser {
 public:
  Parser(const char* tool, const char* usage) : app_(tool), tool_(tool), usage_(usage) {
    app_.set_help_flag("-h,--help", "print the usage and exit");
  }
  CLI::App& app() { return app_; }

  void Parse(int argc, char** argv) {
    try {
      app_.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      std::cout << usage_;
      std::exit(0);
    } catch (const CLI::ParseError& e) {
      Fail(e.what());
    }
  }
  [[noreturn]] void Fail(const std::string& error) const {
    std::cerr << tool_ << ": " << error << "\n" << usage_;
    std::exit(2);
  }

 private:
  CLI::App app_;
  const char* tool_;
  const char* usage_;
};

// The whole of `v` as a number (with `integer`, a whole number of magnitude <= 2e9); false if it is not.
inline bool ParseNumber(const std::string& v, bool integer, double* x) {
  char* end = nullptr;
  *x = std::strtod(v.c_str(), &end);
  return !v.empty() && *end == '\0' && (!integer || (*x == std::floor(*x) && std::fabs(*x) <= 2e9));
}

// `v` split at commas (an empty string gives no item).
inline std::vector<std::string> SplitCommas(const std::string& v) {
  std::vector<std::string> out;
  std::stringstream in(v);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

// Validators with the tools' own words ("" = valid).
inline std::string PositiveNumber(const std::string& v) {
  double x = 0.0;
  if (!ParseNumber(v, false, &x) || !(x > 0.0) || !std::isfinite(x)) return "must be a number > 0, got '" + v + "'";
  return "";
}
// A number in [lo, hi]: every numeric flag has a range, so that 1e-300 or 1e300 is a usage error,
// not an overflow later.
inline CLI::Validator NumberIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& v) -> std::string {
        double x = 0.0;
        if (!ParseNumber(v, false, &x) || !std::isfinite(x) || x < lo || x > hi) {
          std::ostringstream os;
          os << "must be a number in [" << lo << ", " << hi << "], got '" << v << "'";
          return os.str();
        }
        return "";
      },
      "NUMBER");
}
inline CLI::Validator IntegerIn(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& v) -> std::string {
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0' || n < lo || n > hi) {
          return "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'";
        }
        return "";
      },
      "INT");
}

// SEQUENCE_DIR [--config] [--set KEY=VALUE]... [--camera] [--topics] [--out] [--json] [--frames-report]
// [--max-frames] [--pipelined | --realtime [--speed] [--read-ahead] [--decoder-nice]] [--log-level] [--no-progress].
struct ReplayFlags {
  std::string sequence, config = mmvo::kDefaultConfigName, camera, out = "trajectory.txt", json, frames,
                        log_level = "info";
  std::string topics;                  // --topics KEY=TOPIC,... for a rosbag SEQUENCE
  std::vector<std::string> overrides;  // --set KEY=VALUE, applied after the configuration file
  int max_frames = 0;
  bool progress = true;
  mmvo::ReplayMode mode = mmvo::ReplayMode::kSequential;
  double speed = 1.0;
  int read_ahead = 256;
  int decoder_nice = 19;

  void Add(CLI::App& app) {
    app.add_option("SEQUENCE_DIR", sequence, "sequence folder or .bag")->required();
    app.add_option("--config", config);
    app.add_option("--set", overrides)->allow_extra_args(false);
    app.add_option("--camera", camera);
    app.add_option("--topics", topics);
    app.add_option("--out", out);
    app.add_option("--json", json);
    app.add_option("--frames-report", frames);
    app.add_option("--log-level", log_level);
    app.add_flag("!--no-progress", progress);
    app.add_option("--max-frames", max_frames)->transform(IntegerIn(0, 100000000));
    pipelined_ = app.add_flag("--pipelined");
    realtime_ = app.add_flag("--realtime");
    pipelined_->excludes(realtime_);
    speed_ = app.add_option("--speed", speed)->check(NumberIn(mmvo::kMinRealtimeSpeed, mmvo::kMaxRealtimeSpeed));
    read_ahead_ = app.add_option("--read-ahead", read_ahead)->transform(IntegerIn(1, 100000));
    decoder_nice_ = app.add_option("--decoder-nice", decoder_nice)->transform(IntegerIn(0, 19));
  }

  // After parsing: the mode; the per-frame report defaults to <out>.frames.csv.
  void Finish(const Parser& parser) {
    if (realtime_->count() > 0) mode = mmvo::ReplayMode::kRealtime;
    if (pipelined_->count() > 0) mode = mmvo::ReplayMode::kPipelined;
    if ((speed_->count() > 0 || read_ahead_->count() > 0 || decoder_nice_->count() > 0) &&
        mode != mmvo::ReplayMode::kRealtime) {
      parser.Fail("--speed, --read-ahead and --decoder-nice apply to --realtime only");
    }
    if (frames.empty()) {
      const bool txt = out.size() > 4 && out.substr(out.size() - 4) == ".txt";
      frames = (txt ? out.substr(0, out.size() - 4) : out) + ".frames.csv";
    }
  }

  // The replay options these flags set (the config name is the tool's).
  mmvo::ReplayOptions ToReplayOptions(bool stop_on_corrupt, const std::string& config_name) const {
    mmvo::ReplayOptions o;
    o.trajectory_path = out;
    o.frames_path = frames;
    o.json_path = json;
    o.max_frames = max_frames;
    o.progress = progress;
    o.stop_on_corrupt = stop_on_corrupt;
    o.config_name = config_name;
    o.mode = mode;
    o.realtime_speed = speed;
    o.realtime_read_ahead = read_ahead;
    o.realtime_decoder_nice = decoder_nice;
    return o;
  }
  // The session's files (configuration, camera) as inputs no output may replace; RunReplay adds
  // the sequence's own.
  static std::vector<mmvo::RolePath> SessionInputs(const mmvo::TrackingSession& session) {
    return {{session.config_file, "the configuration file"}, {session.camera_file, "the camera file"}};
  }
  void PrintOutputs() const {
    std::cout << "trajectory: " << out << "\nper-frame report: " << frames << "\n";
    if (!json.empty()) std::cout << "summary: " << json << "\n";
  }

 private:
  CLI::Option* pipelined_ = nullptr;
  CLI::Option* realtime_ = nullptr;
  CLI::Option* speed_ = nullptr;
  CLI::Option* read_ahead_ = nullptr;
  CLI::Option* decoder_nice_ = nullptr;
};

// A run in which no frame was tracked says so on stderr, with what the depth held when that is the
// reason, and the tool exits 1: its outputs hold nothing usable.
inline bool NothingTracked(const char* tool, const mmvo::ReplaySummary& summary) {
  if (summary.frames == 0 || summary.tracked_frames > 0) return false;
  std::cerr << tool << ": error: none of the " << summary.frames << " frames was tracked"
            << (summary.depth_problem.empty() ? "" : ": " + summary.depth_problem) << "\n";
  return true;
}

}  // namespace mmvo_cli
