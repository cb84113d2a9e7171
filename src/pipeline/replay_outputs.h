// Internal: the per-frame outputs of a replay (trajectory with origin markers, CSV report).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "mmvo/core/text_output.h"
#include "mmvo/io/trajectory_io.h"
#include "mmvo/tracking/frame_processor.h"

namespace mmvo {

class ReplayOutputs {
 public:
  // `links_path`: the origin links file ("" = none).
  ReplayOutputs(const std::string& trajectory_path, const std::string& frames_path, const std::string& links_path,
                const std::string& header);
  void Write(const FrameResult& result);
  // A frame that was not tracked: a trajectory comment (corrupt) or nothing (dropped), and a CSV
  // line with its state and empty measurement columns, so that every frame appears in the report.
  void NoteCorrupt(int index, double timestamp_s, const std::string& error);
  void NoteDropped(int index, double timestamp_s);

 private:
  void WriteUntrackedLine(int index, double timestamp_s, const char* state);

  TumTrajectoryWriter trajectory_;
  std::optional<LineFileOutput> frames_;  // none without a report path
  std::optional<LineFileOutput> links_;   // none without a links path
};

}  // namespace mmvo
