// Camera files: YAML with a top-level `camera:` map of CameraOptions (config/cameras/*.yaml).
#pragma once

#include <string>

#include "mmvo/core/camera.h"

namespace mmvo {

// Loads and validates a camera file. Throws IoError (unreadable, not YAML) or ConfigError naming
// the file and the key.
PinholeCamera LoadCamera(const std::string& path);

}  // namespace mmvo
