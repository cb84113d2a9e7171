// A named pipeline configuration (config/<name>.yaml): dataset reading + tracker composition.
#pragma once

#include <string>
#include <vector>

#include "mmvo/core/options.h"
#include "mmvo/io/dataset.h"
#include "mmvo/tracking/tracker_options.h"

namespace mmvo {

// The configuration the tools (mmvo_replay, mmvo_bench, mmvo_peer, scripts/run.sh) use when none is
// named; the regression tests track it.
inline constexpr const char kDefaultConfigName[] = "full_map";

struct PipelineConfig {
  std::string name = "orb";  // configuration name (informational)
  std::string description;   // one line on what the configuration enables
  DatasetOptions dataset;    // section `dataset:`
  TrackerOptions tracker;    // section `tracker:`

  void Visit(OptionVisitor& v);
  void Validate() const;
};

// Folders searched for configuration names, in order: $MMVO_CONFIG_DIR, the installed share
// folder, the source tree's config/ (for a build tree).
std::vector<std::string> ConfigSearchDirs();

// `name_or_path` is a YAML file path, or a name looked up as <dir>/<name>.yaml in the search
// folders. Throws ConfigError listing the available names when nothing matches.
std::string FindConfigFile(const std::string& name_or_path);

// Camera files live in <config dir>/cameras/<name>.yaml. Returns "" when not found.
std::string FindCameraFile(const std::string& name);

// Names of the pipeline configurations found in the search folders.
std::vector<std::string> AvailableConfigs();

// Loads, validates and returns the configuration (ConfigError / IoError on any problem).
PipelineConfig LoadPipelineConfig(const std::string& name_or_path);

// Applies command-line assignments `KEY=VALUE` (e.g. "tracker.cme.mode=sequential",
// "tracker.features.detectors=[orb, gftt]"; KEY a dotted path of the configuration, VALUE in YAML
// syntax) through the same option visitor as a file, then validates the result: a malformed
// assignment, an unknown key or a bad value is a ConfigError naming "--set KEY=VALUE" and the key.
void ApplyConfigOverrides(const std::vector<std::string>& assignments, PipelineConfig* config);

// The effective configuration as YAML, for logging at start-up.
std::string DumpPipelineConfig(const PipelineConfig& config);

}  // namespace mmvo
