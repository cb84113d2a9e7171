// Loading and dumping options structs that have a `Visit(OptionVisitor&)` member.
#pragma once

#include <functional>
#include <string>

#include "mmvo/core/options.h"

namespace mmvo {

// Applies the YAML document in `yaml_text` (from `source`, used in messages) to the fields visited by
// `visit`. Keys absent from the document keep their current (default) values. Unknown keys, wrong
// types and out-of-range values throw ConfigError naming "source: key.path". `root_key`, when not
// empty, selects a top-level map of the document (e.g. "camera") and other top-level keys are ignored.
void ApplyYamlText(const std::string& yaml_text, const std::string& source, const VisitFn& visit,
                   const std::string& root_key = "");

// Same, reading the file at `path` (IoError when it is missing or not YAML).
void ApplyYamlFile(const std::string& path, const VisitFn& visit, const std::string& root_key = "");

// The text of the YAML file at `path`; IoError naming it when it is missing, unreadable or not a
// regular file ("configuration file is a directory").
std::string ReadYamlFile(const std::string& path);

// The effective values as a YAML document (every field, nested sections as maps).
std::string DumpYaml(const VisitFn& visit);

}  // namespace mmvo
