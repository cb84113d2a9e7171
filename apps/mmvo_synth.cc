// mmvo_synth: renders a synthetic RGB-D-IMU sequence of the built-in room and writes it to disk in
// the TUM RGB-D or the IndoorMCD layout (see include/mmvo/synth/sequence_writer.h), or as a rosbag
// when MMVO is built with its ROS adapter (ros/include/mmvo_ros/bag_writer.h).
//
// Settings apply in this order: layout defaults, then --config FILE.yaml (top-level `synthetic:`),
// then the other flags. Exit codes: 0 done, 2 bad command line or configuration, 1 failure to write.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <opencv2/core/utility.hpp>
#include <string>
#include <vector>

#include "cli.h"
#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"
#include "mmvo/core/timing.h"
#include "mmvo/pipeline/progress.h"
#include "mmvo/synth/sequence_writer.h"
#include "mmvo/synth/synthetic_sequence.h"
#ifdef MMVO_HAVE_ROS
#include "mmvo_ros/bag_writer.h"
#endif

namespace {

constexpr const char* kUsage = R"(Usage: mmvo_synth --out DIR [options]
       mmvo_synth --layout rosbag --out FILE.bag [options]

Writes a synthetic RGB-D sequence (colour, depth, ground truth, IMU, camera.yaml) to DIR.

  --out DIR               output folder (created; must be empty unless --force), or the .bag file
  --layout L              tum (default), indoormcd (15 Hz, depth in mm) or rosbag (30 Hz, depth in mm;
                          the RealSense driver's topics and message types; needs the ROS adapter)
  --frames N              number of frames (default 300)
  --fps F                 frame rate [Hz]
  --trajectory T          handheld (6-DoF, default) or planar (wheeled base, 3-DoF)
  --speed S               speed multiplier along the trajectory (default 1)
  --seed S                random seed of textures and noise (default 1)
  --config FILE.yaml      options file with a top-level `synthetic:` map
  --motion-blur           enable motion blur (exposure and samples from the config)
  --black-frames LIST     frames with an all-black image, e.g. 50-52,120
  --no-noise              exact depth (quantised only), clean colour, noise-free IMU
  --force                 write into a non-empty DIR
  --quiet                 no progress output
  --opencv-threads N      worker threads of OpenCV's parallel loops (0: none; default: OpenCV's)
  --help                  this text
)";

struct UsageError {
  std::string message;
};

struct Args {
  std::string out, layout = "tum", config;
  std::vector<std::pair<std::string, std::string>> settings;  // flag -> value, in order
  bool force = false, quiet = false;
  int opencv_threads = -1;  // -1: OpenCV's default
};

// The whole of `value` as a number (an integer when `integer`), or throws naming the flag.
double ToNumber(const std::string& flag, const std::string& value, bool integer) {
  double x = 0.0;
  if (!mmvo_cli::ParseNumber(value, integer, &x)) {
    throw UsageError{flag + ": expected " + (integer ? "an integer" : "a number") + ", got '" + value + "'"};
  }
  return x;
}

Args ParseArgs(int argc, char** argv) {
  Args a;
  mmvo_cli::Parser parser("mmvo_synth", kUsage);
  CLI::App& app = parser.app();
  app.add_option("--out", a.out)->required();
  app.add_option("--layout", a.layout);
  app.add_option("--config", a.config);
  app.add_flag("--force", a.force);
  app.add_flag("--quiet", a.quiet);
  app.add_option("--opencv-threads", a.opencv_threads)->transform(mmvo_cli::IntegerIn(0, 1024));
  // The settings apply in command-line order (after the layout defaults and --config).
  const std::vector<std::string> valued = {"--frames", "--fps", "--trajectory", "--speed", "--seed", "--black-frames"};
  for (const std::string& flag : valued) {
    app.add_option(flag)->type_name("VALUE")->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  }
  app.add_flag("--motion-blur");
  app.add_flag("--no-noise");
  parser.Parse(argc, argv);
  std::map<const CLI::Option*, size_t> taken;
  for (const CLI::Option* opt : app.parse_order()) {
    const std::string flag = opt->get_name();
    if (flag == "--motion-blur" || flag == "--no-noise") {
      a.settings.emplace_back(flag, "");
    } else if (std::find(valued.begin(), valued.end(), flag) != valued.end()) {
      a.settings.emplace_back(flag, opt->results().at(taken[opt]++));
    }
  }
  return a;
}

// The layout named by --layout (the rosbag only in a build with the ROS adapter).
mmvo::SequenceLayout LayoutFor(const std::string& name) {
  if (name == "rosbag") {
#ifdef MMVO_HAVE_ROS
    return mmvo_ros::RosbagLayout(mmvo_ros::BagWriteOptions());
#else
    throw UsageError{
        "--layout rosbag: this build has no ROS adapter (install Debian's ROS 1 packages, "
        "scripts/common.sh MMVO_ROS_PACKAGES, and rebuild with MMVO_WITH_ROS=AUTO or ON)"};
#endif
  }
  try {
    return mmvo::FolderLayout(name);
  } catch (const mmvo::ConfigError&) {
    throw UsageError{"--layout: unknown layout '" + name + "' (valid: tum, indoormcd, rosbag)"};
  }
}

mmvo::SyntheticOptions MakeOptions(const Args& a, const mmvo::SequenceLayout& layout) {
  mmvo::SyntheticOptions o;
  layout.apply_defaults(&o);
  if (!a.config.empty()) mmvo::ApplyYamlFile(a.config, mmvo::VisitOf(&o), "synthetic");
  for (const auto& [flag, v] : a.settings) {
    if (flag == "--frames")
      o.frames = static_cast<int>(ToNumber(flag, v, true));
    else if (flag == "--fps")
      o.fps = ToNumber(flag, v, false);
    else if (flag == "--speed")
      o.trajectory.speed_scale = ToNumber(flag, v, false);
    else if (flag == "--seed")
      o.seed = static_cast<int>(ToNumber(flag, v, true));
    else if (flag == "--black-frames")
      o.black_frames = mmvo_cli::SplitCommas(v);
    else if (flag == "--motion-blur")
      o.motion_blur.enabled = true;
    else if (flag == "--no-noise")
      o.sensor.noise = o.imu.noise = false;
    else if (flag == "--trajectory") {
      if (v != "handheld" && v != "planar") {
        throw UsageError{"--trajectory: expected handheld or planar, got '" + v + "'"};
      }
      o.trajectory.type = v;
    }
  }
  o.Validate();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  mmvo::SequenceLayout layout;
  mmvo::SyntheticOptions options;
  try {
    args = ParseArgs(argc, argv);
    layout = LayoutFor(args.layout);
    options = MakeOptions(args, layout);
    // The configuration may not be the output, nor lie inside the folder --force would replace.
    if (!args.config.empty()) {
      mmvo::CheckOutputPaths({{args.out, "--out"}}, {{args.config, "--config"}});
      if (mmvo::IsInsideFolder(args.config, args.out)) {
        throw UsageError{"--out '" + args.out + "' holds --config '" + args.config +
                         "': the sequence written there would replace its own configuration; nothing was written"};
      }
    }
    try {
      layout.check_destination(args.out, args.force);
    } catch (const mmvo::InvalidInput& e) {
      throw UsageError{std::string("--out: ") + e.what()};
    }
  } catch (const UsageError& e) {
    if (e.message.empty()) {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "mmvo_synth: " << e.message << "\n\n" << kUsage;
    return 2;
  } catch (const mmvo::Error& e) {
    std::cerr << "mmvo_synth: " << e.what() << "\n";
    return 2;
  }
  if (args.opencv_threads >= 0) cv::setNumThreads(args.opencv_threads);
  try {
    mmvo::SyntheticSequence sequence(options);
    const mmvo::Stopwatch watch;
    mmvo::ProgressReporter progress_line("mmvo_synth", options.frames, stderr, !args.quiet);
    layout.write(sequence, args.out, [&](int done, int) { progress_line.Update(done); });
    progress_line.Finish();
    if (!args.quiet) {
      std::fprintf(stderr, "mmvo_synth: wrote %d frames (%s, %s) to %s in %.1f s\n", options.frames,
                   args.layout.c_str(), options.trajectory.type.c_str(), args.out.c_str(), watch.ElapsedMs() / 1000.0);
    }
  } catch (const mmvo::Error& e) {
    std::cerr << "\nmmvo_synth: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
