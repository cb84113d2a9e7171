#include "mmvo/synth/synthetic_sequence.h"

#include <spdlog/spdlog.h>

#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/synth/imu_sim.h"
#include "mmvo/synth/renderer.h"
#include "mmvo/synth/sensor_model.h"
#include "synth/texture.h"

namespace mmvo {
namespace {

// Salts that keep the random streams of different purposes apart.
constexpr uint32_t kFrameNoiseSalt = 0x5E45u;
constexpr uint32_t kImuSalt = 0x1A0u;

std::vector<bool> FrameMask(const std::vector<int>& list, int frames) {
  std::vector<bool> mask(frames, false);
  for (int f : list) mask[f] = true;
  return mask;
}

}  // namespace

PinholeCamera SyntheticCamera(double depth_scale, double readout_ms) {
  CameraOptions o;
  o.name = "synthetic";
  o.width = 640;
  o.height = 480;
  o.fx = o.fy = 525.0;
  o.cx = 319.5;
  o.cy = 239.5;
  o.depth_scale = depth_scale;
  o.readout_ms = readout_ms;
  o.timestamp_row = 0.5;
  return PinholeCamera(o);
}

struct SyntheticSequence::Impl {
  // Validates first (the comma expression), before any member is built from the options.
  explicit Impl(const SyntheticOptions& o)
      : options((o.Validate(), o)),
        scene(static_cast<uint32_t>(o.seed)),
        camera(SyntheticCamera(o.depth_scale, o.readout_ms)),
        renderer(scene, camera, o.render),
        sensor(o.sensor, o.depth_scale),
        trajectory(o.trajectory, o.start_time_s),
        black(FrameMask(ParseFrameList(o.black_frames, "synthetic.black_frames"), o.frames)),
        jump(FrameMask(ParseFrameList(o.exposure_jumps.frames, "synthetic.exposure_jumps.frames"), o.frames)) {
    const ExposureJumpOptions& j = o.exposure_jumps;
    if (j.period_frames > 0) {
      for (int i = 0; i < o.frames; ++i) {
        if (i % j.period_frames < j.duration_frames && i >= j.period_frames) jump[i] = true;
      }
    }
    for (int i = 0; i < o.frames; ++i) {
      const double t = o.FrameTimestamp(i);
      ground_truth.push_back({t, trajectory.Pose(t)});
    }
    imu = SimulateImu(trajectory, o.FrameTimestamp(0) - o.imu.lead_in_s, o.FrameTimestamp(o.frames - 1) + 0.1, o.imu,
                      synth_detail::Hash(static_cast<uint32_t>(o.seed), kImuSalt, 0));
  }

  SyntheticOptions options;
  Scene scene;
  PinholeCamera camera;
  Renderer renderer;
  SensorModel sensor;
  SyntheticTrajectory trajectory;
  std::vector<bool> black, jump;
  Trajectory ground_truth;
  ImuSamples imu;
  int next = 0;
  CleanImages images, sub_images;  // scratch, reused between frames
  cv::Mat blurred;
  std::vector<Isometry3> row_poses;

  // The view at time t: one pose, or one per row with a rolling shutter.
  void Render(double t, CleanImages* out) {
    if (!camera.HasRollingShutter()) {
      renderer.Render(trajectory.Pose(t), out);
      return;
    }
    row_poses.resize(camera.height());
    for (int v = 0; v < camera.height(); ++v) row_poses[v] = trajectory.Pose(t + camera.RowTimeOffset(v));
    renderer.Render(row_poses, out);
  }
};

SyntheticSequence::SyntheticSequence(const SyntheticOptions& options) : impl_(std::make_unique<Impl>(options)) {
  Logger("synth")->debug("{}: {} frames at {} Hz, {} IMU samples", Name(), options.frames, options.fps,
                         impl_->imu.size());
}

SyntheticSequence::~SyntheticSequence() = default;

std::string SyntheticSequence::Name() const {
  return "synthetic_" + impl_->options.trajectory.type + "_seed" + std::to_string(impl_->options.seed);
}

int SyntheticSequence::NumFrames() const { return impl_->options.frames; }

ReadResult SyntheticSequence::Next(RgbdFrame* frame) {
  if (impl_->next >= impl_->options.frames) return {ReadStatus::kEnd, ""};
  RenderFrame(impl_->next++, frame);
  return {ReadStatus::kOk, ""};
}

void SyntheticSequence::RenderFrame(int index, RgbdFrame* frame) {
  Impl& m = *impl_;
  const SyntheticOptions& o = m.options;
  if (index < 0 || index >= o.frames) {
    throw InvalidInput("SyntheticSequence::RenderFrame: frame " + std::to_string(index) + " is outside [0, " +
                       std::to_string(o.frames) + ")");
  }
  const double t = o.FrameTimestamp(index);
  m.Render(t, &m.images);
  const cv::Mat* color = &m.images.color;
  if (o.motion_blur.enabled) {
    const int n = o.motion_blur.samples;
    m.blurred = cv::Mat::zeros(m.images.color.size(), CV_32FC3);
    for (int k = 0; k < n; ++k) {
      const double tk = t + ((k + 0.5) / n - 0.5) * o.motion_blur.exposure_s;
      m.Render(tk, &m.sub_images);
      m.blurred += m.sub_images.color;
    }
    m.blurred *= 1.0 / n;
    color = &m.blurred;
  }
  const uint32_t seed =
      synth_detail::Hash(static_cast<uint32_t>(o.seed), static_cast<uint32_t>(index), kFrameNoiseSalt);
  m.sensor.Color(*color, m.jump[index] ? o.exposure_jumps.gain : 1.0, seed, &frame->color);
  m.sensor.Depth(m.images.depth_m, seed, &frame->depth_raw);
  if (m.black[index]) {
    frame->color.setTo(cv::Scalar::all(0));
    if (o.black_frames_zero_depth) frame->depth_raw.setTo(cv::Scalar::all(0));
  }
  frame->index = index;
  frame->timestamp_s = t;
  frame->depth_timestamp_s = t;
  frame->depth_scale = o.depth_scale;
  frame->color_path.clear();
}

void SyntheticSequence::Rewind() { impl_->next = 0; }

const Trajectory& SyntheticSequence::GroundTruth() const { return impl_->ground_truth; }
const ImuSamples& SyntheticSequence::Imu() const { return impl_->imu; }

std::vector<double> SyntheticSequence::FrameTimestamps() const {
  std::vector<double> out;
  for (const auto& p : impl_->ground_truth) out.push_back(p.timestamp_s);
  return out;
}

const PinholeCamera& SyntheticSequence::camera() const { return impl_->camera; }
const SyntheticTrajectory& SyntheticSequence::trajectory() const { return impl_->trajectory; }
const Scene& SyntheticSequence::scene() const { return impl_->scene; }
const SyntheticOptions& SyntheticSequence::options() const { return impl_->options; }

std::unique_ptr<SequenceReader> MakeSyntheticSequence(const SyntheticOptions& options) {
  return std::make_unique<SyntheticSequence>(options);
}

}  // namespace mmvo
