#include "mmvo/baseline/rgbd_odometry.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>
#include <vector>

#include "mmvo/core/error.h"
#include "mmvo/core/logging.h"
#include "mmvo/core/options.h"
#include "mmvo/core/timing.h"
#include "mmvo/tracking/motion_model.h"

namespace mmvo {

void RgbdBaselineOptions::Visit(OptionVisitor& v) {
  v.Field("method", &method, "rgbd (RgbdOdometry) | icp (RgbdICPOdometry)", {"rgbd", "icp"});
  v.Field("min_depth_m", &min_depth_m, "nearest usable depth [m]", Range::NonNegative());
  v.Field("max_depth_m", &max_depth_m, "farthest usable depth [m]", Range::Positive());
  v.Field("max_depth_diff_m", &max_depth_diff_m, "max depth difference of a correspondence [m]", Range::Positive());
  v.Field("max_points_part", &max_points_part, "share of pixels sampled per level", {0.0, 1.0, true});
  v.Field("pyramid_levels", &pyramid_levels, "pyramid levels", Range::Closed(1, 8));
  v.Field("iterations", &iterations, "iterations per level but the coarsest", Range::AtLeast(1));
  v.Field("iterations_coarsest", &iterations_coarsest, "iterations on the coarsest level", Range::AtLeast(1));
  v.Field("min_gradient_magnitude", &min_gradient_magnitude, "weakest usable intensity gradient", Range::NonNegative());
  v.Field("max_translation_m", &max_translation_m, "largest accepted translation per frame [m]", Range::Positive());
  v.Field("max_rotation_deg", &max_rotation_deg, "largest accepted rotation per frame [deg]", {0.0, 180.0, true});
  v.Field("undistort", &undistort, "remap colour and depth to the ideal pinhole before the odometry");
}

void RgbdBaselineOptions::Validate() const {
  RgbdBaselineOptions copy = *this;
  CheckRanges(VisitOf(&copy), "baseline");
  if (min_depth_m >= max_depth_m) throw ConfigError("baseline: min_depth_m must be < max_depth_m");
}

std::string BaselineConfigName(const RgbdBaselineOptions& options) { return "opencv_" + options.method; }

namespace {

cv::Ptr<cv::rgbd::Odometry> CreateOdometry(const RgbdBaselineOptions& o, const PinholeCamera& camera) {
  const cv::Mat K(camera.K());  // CV_64F 3x3, copied
  std::vector<int> iterations(o.pyramid_levels, o.iterations);
  iterations.back() = o.iterations_coarsest;
  const std::vector<float> gradients(o.pyramid_levels, static_cast<float>(o.min_gradient_magnitude));
  const auto min_d = static_cast<float>(o.min_depth_m), max_d = static_cast<float>(o.max_depth_m);
  const auto diff = static_cast<float>(o.max_depth_diff_m), part = static_cast<float>(o.max_points_part);
  if (o.method == "icp") {
    auto odo = cv::rgbd::RgbdICPOdometry::create(K, min_d, max_d, diff, part, iterations, gradients);
    odo->setMaxTranslation(o.max_translation_m);
    odo->setMaxRotation(o.max_rotation_deg);
    return odo;
  }
  auto odo = cv::rgbd::RgbdOdometry::create(K, min_d, max_d, diff, iterations, gradients, part);
  odo->setMaxTranslation(o.max_translation_m);
  odo->setMaxRotation(o.max_rotation_deg);
  return odo;
}

// Metres, NaN where the sensor has no measurement: OpenCV masks NaN, and a NaN also keeps the
// depth pyramid from averaging holes (0) into valid depth at their borders.
cv::Mat DepthForOpenCv(const RgbdFrame& frame) {
  cv::Mat depth = frame.DepthMeters();
  depth.setTo(std::numeric_limits<float>::quiet_NaN(), frame.depth_raw == 0);
  return depth;
}

Isometry3 ToIsometry(const cv::Mat& Rt) {
  Isometry3 T = Isometry3::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = Rt.at<double>(r, c);
  }
  return T;
}

}  // namespace

struct RgbdBaseline::State {
  PinholeCamera camera;
  cv::Ptr<cv::rgbd::Odometry> odometry;
  ConstantVelocityModel motion;
  cv::Ptr<cv::rgbd::OdometryFrame> reference;  // see Track(); caches prepared
  Isometry3 T_origin_ref = Isometry3::Identity();
  bool started = false;
  bool failed_last = false;                // the latest frame with depth was not tracked
  cv::Mat undistort_map1, undistort_map2;  // empty: images are used as recorded
};

RgbdBaseline::RgbdBaseline(const RgbdBaselineOptions& options, const PinholeCamera& camera)
    : options_(options), state_(std::make_unique<State>()) {
  options_.Validate();
  state_->camera = camera;
  state_->odometry = CreateOdometry(options_, camera);
  if (options_.undistort && camera.HasDistortion()) {
    const cv::Mat K(camera.K());
    cv::initUndistortRectifyMap(K, camera.DistCoeffs(), cv::Mat(), K, cv::Size(camera.width(), camera.height()),
                                CV_16SC2, state_->undistort_map1, state_->undistort_map2);
  } else if (camera.HasDistortion()) {
    Logger("baseline")->info("camera '{}' has distortion; OpenCV's odometry uses K only", camera.options().name);
  }
}

RgbdBaseline::~RgbdBaseline() = default;

BaselineResult RgbdBaseline::Track(const RgbdFrame& frame) {
  const Stopwatch total;
  const PinholeCamera& camera = state_->camera;
  const cv::Size size(camera.width(), camera.height());
  const auto where = [&frame]() {
    return "baseline: frame " + std::to_string(frame.index) +
           (frame.color_path.empty() ? "" : " (" + frame.color_path + ")");
  };
  if (frame.color.type() != CV_8UC3 || frame.color.size() != size) {
    throw InvalidInput(where() + ": colour must be 8-bit BGR of the camera's size " + std::to_string(size.width) + "x" +
                       std::to_string(size.height));
  }
  if (!frame.depth_raw.empty() && (frame.depth_raw.type() != CV_16UC1 || frame.depth_raw.size() != size)) {
    throw InvalidInput(where() + ": depth must be CV_16UC1 of the camera's size");
  }
  BaselineResult r;
  r.frame_index = frame.index;
  r.timestamp_s = frame.timestamp_s;

  cv::Ptr<cv::rgbd::OdometryFrame> current;
  const Stopwatch prepare;
  if (!frame.depth_raw.empty()) {
    cv::Mat gray, depth = DepthForOpenCv(frame);
    cv::cvtColor(frame.color, gray, cv::COLOR_BGR2GRAY);
    if (!state_->undistort_map1.empty()) {
      // Nearest neighbour for depth: interpolating across a depth edge would invent surfaces.
      cv::Mat gray_u, depth_u;
      cv::remap(gray, gray_u, state_->undistort_map1, state_->undistort_map2, cv::INTER_LINEAR);
      cv::remap(depth, depth_u, state_->undistort_map1, state_->undistort_map2, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
                cv::Scalar::all(std::numeric_limits<float>::quiet_NaN()));
      gray = gray_u;
      depth = depth_u;
    }
    current = cv::rgbd::OdometryFrame::create(gray, depth, cv::Mat(), cv::Mat(), frame.index);
    // Every frame is the source once and the reference next: build all its caches here, once.
    state_->odometry->prepareFrameCache(current, cv::rgbd::OdometryFrame::CACHE_ALL);
  }
  r.stage_ms["prepare"] = prepare.ElapsedMs();

  const Stopwatch odometry;
  if (!state_->started) {
    // The first frame anchors origin 0, with or without depth.
    r.state = TrackingState::kTracking;
    r.success = true;
    r.new_origin = true;
    state_->started = true;
  } else {
    r.T_origin_cam = state_->motion.Predict(frame.timestamp_s);
    if (current && state_->reference) {
      // Identity initial motion, as OpenCV's own evaluation sample does.
      cv::Mat Rt;  // T_ref_cur: maps current-frame points into the reference frame
      if (state_->odometry->compute(current, state_->reference, Rt)) {
        r.T_origin_cam = state_->T_origin_ref * ToIsometry(Rt);
        r.success = true;
      } else {
        ++failures_;
      }
    }
    r.state = r.success ? TrackingState::kTracking : TrackingState::kPredicted;
  }
  r.stage_ms["odometry"] = odometry.ElapsedMs();

  state_->motion.Add(frame.timestamp_s, r.T_origin_cam);
  // The reference stays the latest tracked frame across one failure, so that a single bad frame
  // (black-out, blur) does not cost the next one too; after two failures in a row the old reference
  // is likely out of view and the current frame, with its predicted pose, re-anchors the chain.
  if (current && (r.success || state_->failed_last || !state_->reference)) {
    state_->reference = current;
    state_->T_origin_ref = r.T_origin_cam;
  }
  if (current) state_->failed_last = !r.success;
  r.stage_ms["total"] = total.ElapsedMs();
  return r;
}

FrameResult ToFrameResult(const BaselineResult& b) {
  FrameResult r;
  r.frame_index = b.frame_index;
  r.timestamp_s = b.timestamp_s;
  r.state = b.state;
  r.origin_id = 0;
  r.new_origin = b.new_origin;
  r.T_origin_cam = b.T_origin_cam;
  r.T_keyframe_cam = b.T_origin_cam;
  r.stage_ms = b.stage_ms;
  return r;
}

PreparedFrame RgbdBaseline::Prepare(const RgbdFrame& frame) {
  PreparedFrame p;
  p.frame = frame;
  return p;
}

FrameResult RgbdBaseline::Process(PreparedFrame prepared) { return ToFrameResult(Track(prepared.frame)); }

}  // namespace mmvo
