#include "mmvo/synth/synthetic_options.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "mmvo/core/error.h"
#include "mmvo/core/options.h"

namespace mmvo {
namespace {

// A non-negative decimal integer, the whole string.
bool ParseIndex(const std::string& s, int* out) {
  if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), ::isdigit)) return false;
  *out = std::atoi(s.c_str());
  return true;
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

}  // namespace

void MotionBlurOptions::Visit(OptionVisitor& v) {
  v.Field("enabled", &enabled, "average sub-frame renders over the exposure");
  v.Field("exposure_s", &exposure_s, "exposure time [s]", Range::Closed(0.0, 0.2));
  v.Field("samples", &samples, "sub-frame renders per frame", Range::Closed(2, 32));
}

void ExposureJumpOptions::Visit(OptionVisitor& v) {
  v.Field("frames", &frames, "frames (indices or a-b ranges) rendered with the gain");
  v.Field("period_frames", &period_frames, "period of periodic jumps [frames] (0 = none)", Range::NonNegative());
  v.Field("duration_frames", &duration_frames, "length of a periodic jump [frames]", Range::AtLeast(1));
  v.Field("gain", &gain, "brightness factor during a jump", Range::Closed(0.05, 20.0));
}

void SyntheticOptions::Visit(OptionVisitor& v) {
  v.Field("frames", &frames, "number of frames", Range::Closed(1, 1000000));
  v.Field("fps", &fps, "frame rate [Hz]", Range::Closed(1.0, 200.0));
  v.Field("start_time_s", &start_time_s, "timestamp of frame 0 [s]", Range::NonNegative());
  v.Field("seed", &seed, "random seed (textures, noise)", Range::NonNegative());
  v.Field("depth_scale", &depth_scale, "raw depth units per metre", Range::Closed(1.0, 65535.0));
  v.Field("readout_ms", &readout_ms,
          "rolling shutter: first-to-last row delay of colour and depth, 0 = global shutter [ms]",
          Range::Closed(0.0, 1000.0));
  v.Nested("trajectory", &trajectory);
  v.Nested("render", &render);
  v.Nested("sensor", &sensor);
  v.Nested("motion_blur", &motion_blur);
  v.Nested("exposure_jumps", &exposure_jumps);
  v.Field("black_frames", &black_frames, "frames (indices or a-b ranges) with all-zero colour");
  v.Field("black_frames_zero_depth", &black_frames_zero_depth, "black frames also lose depth");
  v.Nested("imu", &imu);
}

void SyntheticOptions::Validate() const {
  SyntheticOptions copy = *this;
  CheckRanges(VisitOf(&copy), "synthetic");
  sensor.Validate();
  auto check_list = [&](const std::vector<std::string>& items, const std::string& key) {
    const std::vector<int> list = ParseFrameList(items, key);
    if (!list.empty() && list.back() >= frames) {
      throw ConfigError(key + ": frame " + std::to_string(list.back()) + " is beyond the last frame (" +
                        std::to_string(frames - 1) + ")");
    }
  };
  check_list(black_frames, "synthetic.black_frames");
  check_list(exposure_jumps.frames, "synthetic.exposure_jumps.frames");
  if (motion_blur.enabled && motion_blur.exposure_s * fps > 1.0) {
    throw ConfigError("synthetic.motion_blur.exposure_s: longer than a frame interval (1 / fps)");
  }
  if (readout_ms * 1e-3 * fps > 1.0) {
    throw ConfigError("synthetic.readout_ms: longer than a frame interval (1 / fps)");
  }
}

double SyntheticOptions::FrameTimestamp(int index) const { return start_time_s + std::round(index * 1e6 / fps) * 1e-6; }

std::vector<int> ParseFrameList(const std::vector<std::string>& items, const std::string& key) {
  std::vector<int> out;
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string item = Trim(items[i]);
    auto fail = [&](const std::string& why) {
      throw ConfigError(key + ": item " + std::to_string(i + 1) + " '" + items[i] + "' " + why);
    };
    const size_t dash = item.find('-', 1);
    int a = 0, b = 0;
    if (dash == std::string::npos) {
      if (!ParseIndex(item, &a)) fail("is not a frame index (a non-negative integer) or a range a-b");
      b = a;
    } else if (!ParseIndex(Trim(item.substr(0, dash)), &a) || !ParseIndex(Trim(item.substr(dash + 1)), &b)) {
      fail("is not a frame index (a non-negative integer) or a range a-b");
    } else if (b < a) {
      fail("is a decreasing range");
    }
    if (b > 10000000) fail("is beyond any sequence length");
    for (int f = a; f <= b; ++f) out.push_back(f);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace mmvo
