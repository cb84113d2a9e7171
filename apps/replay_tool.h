// The main that both replay tools share (not part of libmmvo): mmvo_replay runs MMVO's Tracker and
// mmvo_peer OpenCV's odometry through the same session, replay loop, outputs, signals and exit
// status. A tool says only what is its own: the processor for the session and its extra lines.
#pragma once

#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include "cli.h"
#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/pipeline/replay.h"
#include "mmvo/pipeline/session.h"
#include "mmvo/tracking/frame_processor.h"
#include "sequence_opener.h"
#include "stop_signal.h"

namespace mmvo_cli {

struct ReplayTool {
  const char* name = "";  // "mmvo_replay": messages and the summary's tool
  // Before the session is opened: the tool's own options read and checked (may be empty).
  std::function<void()> prepare;
  // The processor for the opened session; it completes the replay options with what is the
  // tool's (the configuration's name in the summary, further outputs and inputs).
  std::function<std::unique_ptr<mmvo::FrameProcessor>(const mmvo::TrackingSession&, mmvo::ReplayOptions*)> make;
  // After the summary: the tool's own lines (may be empty).
  std::function<void(const mmvo::FrameProcessor&)> report;
};

// Exit status: 0, 1 when no frame was tracked, 2 for an error that names what and where, 3 for an
// internal error, 128 + the signal when SIGINT, SIGTERM or SIGHUP stopped the run (its outputs then
// hold the frames so far).
inline int RunReplayTool(const ReplayFlags& args, const ReplayTool& tool) {
  try {
    mmvo::SetLogLevel(args.log_level);
    if (tool.prepare) tool.prepare();
    mmvo::TrackingSession session = mmvo::OpenTrackingSession(args.sequence, args.config, args.camera, args.overrides,
                                                              SequenceOpenerFor(args.sequence, args.topics));
    mmvo::ReplayOptions options = args.ToReplayOptions(session.config.dataset.on_corrupt_frame == "stop", "");
    options.tool = tool.name;
    options.inputs = ReplayFlags::SessionInputs(session);
    const std::unique_ptr<mmvo::FrameProcessor> processor = tool.make(session, &options);
    options.stop = &StopFlag();  // stop at a frame boundary, outputs complete
    InstallStopSignalHandlers();
    const mmvo::ReplaySummary summary = mmvo::RunReplay(*session.reader, *processor, options);
    std::cout << mmvo::ReplaySummaryText(summary);
    if (tool.report) tool.report(*processor);
    args.PrintOutputs();
    if (!options.keyframes_path.empty()) std::cout << "keyframes: " << options.keyframes_path << "\n";
    if (!options.links_path.empty()) std::cout << "origin links: " << options.links_path << "\n";
    if (summary.interrupted) {
      std::cerr << tool.name << ": interrupted by signal " << StopSignal() << " after " << summary.frames
                << " frames; the outputs hold them\n";
      return 128 + StopSignal();
    }
    return NothingTracked(tool.name, summary) ? 1 : 0;
  } catch (const mmvo::Error& e) {
    std::cerr << tool.name << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << tool.name << ": internal error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace mmvo_cli
