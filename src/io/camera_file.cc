#include "mmvo/io/camera_file.h"

#include "mmvo/config/yaml_options.h"
#include "mmvo/core/error.h"

namespace mmvo {

PinholeCamera LoadCamera(const std::string& path) {
  CameraOptions options;
  ApplyYamlFile(path, VisitOf(&options), "camera");
  try {
    options.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return PinholeCamera(options);
}

}  // namespace mmvo
