#include "bag_fuzz_target.h"

#include <rosbag/bag.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo_ros/bag_sequence.h"

namespace mmvo_ros::fuzz {

int RosbagFile(const uint8_t* data, size_t size) {
  static const bool quiet = [] {
    mmvo::SetLogLevel("off");
    return true;
  }();
  (void)quiet;
  // Every rosbag::Bag loads its encryption plugin (pluginlib, dlopen) and unloads it when it goes:
  // half of each execution went to relocating and unmapping that library. A Bag alive for the
  // whole run keeps it loaded, so each input's Bag only takes a reference.
  static const rosbag::Bag keep_plugin_loaded;
  (void)keep_plugin_loaded;
  const char* tmp = std::getenv("TMPDIR");
  const std::string path = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/mmvo_fuzz_" +
                           std::to_string(::getpid()) + "_recording.bag";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    mmvo::DatasetOptions dataset;
    dataset.unpaired_color = (size > 0 && (data[0] & 1)) ? "keep" : "drop";
    const auto reader = OpenBagSequence(path, BagTopics{}, dataset);
    mmvo::RgbdFrame frame;
    for (int i = 0; i < 64 && reader->Next(&frame).status != mmvo::ReadStatus::kEnd; ++i) {
    }
    mmvo::CameraOptions camera;
    reader->EmbeddedCamera(&camera);
  } catch (const mmvo::Error&) {
  }
  return 0;
}

}  // namespace mmvo_ros::fuzz
