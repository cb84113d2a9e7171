// Helpers shared by the test binaries.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mmvo/core/camera.h"
#include "mmvo/io/sequence.h"
#include "mmvo/synth/synthetic_options.h"

namespace mmvo::test {

// The intrinsics and radial-tangential distortion of the TUM fr1 camera (config/cameras/tum_fr1.yaml),
// the other fields at their defaults: for tests of the geometry that should see a real lens.
CameraOptions TumFr1Camera();

// Root of the source tree (where CMakeLists.txt is).
std::string SourceDir();
// ../shared/data relative to the source tree; empty when it does not exist.
std::string SharedDataDir();
// A fresh empty directory under the build tree, unique per call ("tmp/<tag>-<n>").
std::string MakeTempDir(const std::string& tag);
// Writes `text` to `path` (creating parent folders).
void WriteFile(const std::string& path, const std::string& text);
// The whole file as text; empty when it cannot be read (the test's assertions then fail).
std::string ReadFile(const std::string& path);

// A sequence read once into memory; every copy replays all of it from the first frame (copies share
// the frames' images, which nobody writes). Corrupt frames are not kept.
class MemorySequence final : public SequenceReader {
 public:
  explicit MemorySequence(SequenceReader& source);
  std::string Name() const override;
  int NumFrames() const override;
  ReadResult Next(RgbdFrame* frame) override;
  const Trajectory& GroundTruth() const override;
  const ImuSamples& Imu() const override;
  std::vector<double> FrameTimestamps() const override;
  std::string CalibrationFile() const override;

 private:
  struct Data;
  std::shared_ptr<const Data> data_;
  size_t next_ = 0;
};

// The synthetic sequence of `options`, rendered at the first call for those options and kept for
// the process (the two most recent option sets): tests that track one rendered scene with several
// configurations render it once. Not thread-safe.
struct RenderedScene {
  MemorySequence sequence;
  PinholeCamera camera;
};
RenderedScene RenderOnce(const SyntheticOptions& options);

}  // namespace mmvo::test
