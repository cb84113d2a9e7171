#include "mmvo/pipeline/pipeline_config.h"

#include <cstdlib>
#include <filesystem>
#include <set>

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"

namespace fs = std::filesystem;

namespace mmvo {

void PipelineConfig::Visit(OptionVisitor& v) {
  v.Field("name", &name, "configuration name");
  v.Field("description", &description, "what the configuration enables");
  v.Nested("dataset", &dataset);
  v.Nested("tracker", &tracker);
}

void PipelineConfig::Validate() const {
  dataset.Validate();
  tracker.Validate();
}

std::vector<std::string> ConfigSearchDirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("MMVO_CONFIG_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back((exe.parent_path().parent_path() / "share" / "mmvo" / "config").string());  // PREFIX/bin/tool
    // PREFIX/lib/mmvo/mmvo_node: the catkin layout roslaunch expects.
    dirs.push_back((exe.parent_path().parent_path().parent_path() / "share" / "mmvo" / "config").string());
  }
  dirs.emplace_back(MMVO_SOURCE_CONFIG_DIR);
  return dirs;
}

std::vector<std::string> AvailableConfigs() {
  std::set<std::string> names;
  for (const auto& dir : ConfigSearchDirs()) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".yaml") names.insert(entry.path().stem().string());
    }
  }
  return {names.begin(), names.end()};
}

std::string FindConfigFile(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos || fs::path(name_or_path).extension() == ".yaml") {
    RequireRegularFile(name_or_path, "configuration file");
    return name_or_path;
  }
  for (const auto& dir : ConfigSearchDirs()) {
    const fs::path p = fs::path(dir) / (name_or_path + ".yaml");
    if (fs::is_regular_file(p)) return p.string();
  }
  std::string names;
  for (const auto& n : AvailableConfigs()) names += (names.empty() ? "" : ", ") + n;
  throw ConfigError("unknown configuration '" + name_or_path + "'; available: " + names);
}

std::string FindCameraFile(const std::string& name) {
  for (const auto& dir : ConfigSearchDirs()) {
    const fs::path p = fs::path(dir) / "cameras" / (name + ".yaml");
    if (fs::is_regular_file(p)) return p.string();
  }
  return "";
}

PipelineConfig LoadPipelineConfig(const std::string& name_or_path) {
  const std::string path = FindConfigFile(name_or_path);
  PipelineConfig config;
  config.name.clear();  // a file must name itself: an empty or truncated file is not a configuration
  ApplyYamlFile(path, VisitOf(&config));
  try {
    config.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
  if (config.name.empty()) {
    throw ConfigError(path + ": name: missing (every configuration file names itself; is the file empty?)");
  }
  return config;
}

void ApplyConfigOverrides(const std::vector<std::string>& assignments, PipelineConfig* config) {
  for (const std::string& a : assignments) {
    const std::string source = "--set " + a;
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(source + ": expected KEY=VALUE, e.g. tracker.cme.mode=joint");
    if (a.find('\n') != std::string::npos) throw ConfigError(source + ": a value must fit on one line");
    const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
    // The dotted path becomes nested block maps; the value stays YAML text so that lists and
    // quoted strings read exactly as in a file.
    std::string yaml, indent;
    size_t begin = 0;
    for (;;) {
      const size_t dot = key.find('.', begin);
      const std::string part = key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
      if (part.empty() || part.find_first_of(" :#{}[],&*!|>'\"%@`") != std::string::npos) {
        throw ConfigError(source + ": '" + key + "' is not a dotted key path");
      }
      yaml += indent + part + ":";
      if (dot == std::string::npos) break;
      yaml += "\n";
      indent += "  ";
      begin = dot + 1;
    }
    yaml += " " + (value.empty() ? std::string("''") : value) + "\n";
    ApplyYamlText(yaml, source, VisitOf(config));
  }
  try {
    config->Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("after --set: ") + e.what());
  }
}

std::string DumpPipelineConfig(const PipelineConfig& config) {
  PipelineConfig copy = config;
  return DumpYaml(VisitOf(&copy));
}

}  // namespace mmvo
