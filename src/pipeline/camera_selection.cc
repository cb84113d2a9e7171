#include "mmvo/pipeline/camera_selection.h"

#include <filesystem>
#include <regex>

#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"
#include "mmvo/io/sequence.h"
#include "mmvo/pipeline/pipeline_config.h"

namespace fs = std::filesystem;

namespace mmvo {

std::string TumCameraFromFolderName(const std::string& sequence_dir) {
  std::string name = fs::path(sequence_dir).filename().string();
  if (name.empty()) name = fs::path(sequence_dir).parent_path().filename().string();
  static const std::regex pattern("(freiburg|fr)([123])(?![0-9])");
  std::smatch m;
  if (std::regex_search(name, m, pattern)) return "tum_fr" + m[2].str();
  return "";
}

std::string ResolveCameraFile(const std::string& sequence_dir, const std::string& camera_flag,
                              const SequenceReader* reader) {
  if (!camera_flag.empty()) {
    if (fs::is_regular_file(camera_flag)) return camera_flag;
    // A path to something that is not a file (a directory, /dev/zero) is refused as what it is.
    const std::string kind = NotARegularFile(camera_flag);
    if (!kind.empty()) throw IoError(camera_flag, 0, "--camera " + kind);
    const std::string named = FindCameraFile(camera_flag);
    if (!named.empty()) return named;
    throw ConfigError("--camera '" + camera_flag + "': neither a file nor a camera in config/cameras/");
  }
  if (reader && !reader->CalibrationFile().empty()) return reader->CalibrationFile();
  const std::string tum = TumCameraFromFolderName(sequence_dir);
  if (!tum.empty()) {
    const std::string path = FindCameraFile(tum);
    if (!path.empty()) return path;
  }
  throw ConfigError("cannot tell the camera of '" + sequence_dir +
                    "': its folder name names no TUM camera (freiburg1/2/3 or fr1/2/3) and it ships no "
                    "camera.yaml; pass --camera FILE or a name (tum_fr1, tum_fr2, tum_fr3, indoormcd_front)");
}

}  // namespace mmvo
