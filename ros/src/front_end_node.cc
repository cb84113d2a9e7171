#include "mmvo_ros/front_end_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "mmvo/core/error.h"
#include "mmvo/core/file_paths.h"
#include "mmvo/core/timing.h"
#include "mmvo/imu/imu_options.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/io/trajectory_io.h"
#include "mmvo/pipeline/live.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/tracking/tracker.h"
#include "mmvo_ros/message_conversion.h"
#include "node_params.h"

namespace mmvo_ros {

namespace {

using node_params::Param;

using SyncPolicy = message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::Image>;

std::string Fixed(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

diagnostic_msgs::KeyValue Kv(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

}  // namespace

FrontEndParams FrontEndParams::FromRos(const ros::NodeHandle& pnh) {
  FrontEndParams p;
  p.config = Param(pnh, "config", p.config);
  if (pnh.hasParam("set")) {
    // A list (from a launch file or rosparam), or one string with ';' between the overrides (the
    // command line's _set:=..., where roscpp takes the value as a plain string).
    std::string joined;
    if (pnh.getParam("set", joined)) {
      std::stringstream items(joined);
      std::string item;
      while (std::getline(items, item, ';')) {
        if (!item.empty()) p.overrides.push_back(item);
      }
    } else if (!pnh.getParam("set", p.overrides)) {
      throw mmvo::ConfigError("~set: must be a list of \"KEY=VALUE\" strings or one string \"K=V;K=V\"");
    }
  }
  p.camera = Param(pnh, "camera", p.camera);
  p.color_topic = Param(pnh, "color_topic", p.color_topic);
  p.depth_topic = Param(pnh, "depth_topic", p.depth_topic);
  p.info_topic = Param(pnh, "info_topic", p.info_topic);
  p.imu_topic = Param(pnh, "imu_topic", p.imu_topic);
  p.origin_frame = Param(pnh, "origin_frame", p.origin_frame);
  p.camera_frame = Param(pnh, "camera_frame", p.camera_frame);
  p.policy = Param(pnh, "policy", p.policy);
  p.imu_wait_ms = Param(pnh, "imu_wait_ms", p.imu_wait_ms);
  p.sync_slop_s = Param(pnh, "sync_slop_s", p.sync_slop_s);
  p.queue_size = Param(pnh, "queue_size", p.queue_size);
  p.publish_tf = Param(pnh, "publish_tf", p.publish_tf);
  p.diagnostics_period_s = Param(pnh, "diagnostics_period_s", p.diagnostics_period_s);
  p.trajectory_out = Param(pnh, "trajectory_out", p.trajectory_out);
  p.opencv_threads = Param(pnh, "opencv_threads", p.opencv_threads);
  p.Validate();
  return p;
}

void FrontEndParams::Validate() const {
  if (color_topic.empty() || depth_topic.empty())
    throw mmvo::ConfigError("~color_topic and ~depth_topic cannot be empty");
  if (camera.empty() && info_topic.empty()) throw mmvo::ConfigError("~info_topic is empty and no ~camera is given");
  if (origin_frame.empty()) throw mmvo::ConfigError("~origin_frame cannot be empty");
  // Bounded above too: ros::Duration throws outside 32-bit seconds, and no pairing or report needs more.
  if (!(sync_slop_s > 0.0 && sync_slop_s <= 10.0)) {
    throw mmvo::ConfigError("~sync_slop_s: must be a number in (0, 10] [s], got " + std::to_string(sync_slop_s));
  }
  if (queue_size < 1 || queue_size > 10000) {
    throw mmvo::ConfigError("~queue_size: must be in [1, 10000], got " + std::to_string(queue_size));
  }
  if (!(diagnostics_period_s > 0.0 && diagnostics_period_s <= 3600.0)) {
    throw mmvo::ConfigError("~diagnostics_period_s: must be in (0, 3600] [s], got " +
                            std::to_string(diagnostics_period_s));
  }
  if (opencv_threads < -1 || opencv_threads > 1024) {
    throw mmvo::ConfigError("~opencv_threads: must be -1 (OpenCV's default) or 0..1024, got " +
                            std::to_string(opencv_threads));
  }
  mmvo::LiveOptions live;
  live.policy = policy;
  live.imu_wait_ms = imu_wait_ms;
  try {
    live.Validate();
  } catch (const mmvo::ConfigError& e) {
    throw mmvo::ConfigError(std::string("~") +
                            (std::string(e.what()).find("policy") != std::string::npos ? "policy" : "imu_wait_ms") +
                            ": " + e.what());
  }
}

struct FrontEndNode::Impl {
  Impl(ros::NodeHandle n, ros::NodeHandle pn, const FrontEndParams& p) : nh(n), pnh(pn), params(p) {}

  ros::NodeHandle nh, pnh;
  FrontEndParams params;
  mmvo::PipelineConfig config;

  // The tracker and its live feed exist once the camera is known.
  std::mutex mu;  // guards the members up to `stats`
  std::optional<mmvo::CameraOptions> camera;
  std::unique_ptr<mmvo::Tracker> tracker;
  std::unique_ptr<mmvo::LiveTracking> live;
  std::deque<std::pair<int, ros::Time>> stamps;  // accepted position -> original header stamp
  int accepted = 0;
  std::string camera_frame;
  std::optional<mmvo::CameraOptions> last_refused;  // the last changed camera_info warned about
  // The newest frame that came before the camera was known: tracked first once it is, so that a
  // driver whose camera_info trails its first images loses no frame.
  std::optional<std::pair<mmvo::RgbdFrame, ros::Time>> pending;
  // IMU samples from before the camera was known (the newest kPendingImu): the tracker's IMU
  // initialisation uses the motion before the first frame, as it does for recordings.
  static constexpr size_t kPendingImu = 4000;
  std::deque<mmvo::ImuSample> pending_imu;

  std::mutex stats_mu;
  long long frames = 0, dropped = 0, skipped = 0, lost = 0;
  mmvo::StageTimings period;               // since the last diagnostics message
  std::map<std::string, int> period_runs;  // frames each detector ran on (the time budget's choice)
  double period_scale_sum = 0.0, last_budget_ms = 0.0;
  std::string state = "waiting";
  int origin = -1;

  std::atomic<bool> shutting_down{false};
  std::thread worker;
  std::unique_ptr<mmvo::TumTrajectoryWriter> trajectory;

  ros::Publisher odom_pub, keyframe_pub, state_pub, diag_pub, link_pub;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf;
  std::unique_ptr<message_filters::Subscriber<sensor_msgs::Image>> color_sub, depth_sub;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync;
  ros::Subscriber info_sub, imu_sub;
  ros::Timer diag_timer;

  void Skip(const char* what) {
    const std::lock_guard<std::mutex> lock(stats_mu);
    ++skipped;
    (void)what;
  }

  // With the camera known: a tracker and its live feed, and the thread that runs it.
  void StartTracker(const mmvo::CameraOptions& c) {
    camera = c;
    tracker = std::make_unique<mmvo::Tracker>(config.tracker, mmvo::PinholeCamera(c));
    mmvo::LiveOptions lo;
    lo.policy = params.policy;
    lo.imu_wait_ms = params.imu_wait_ms;
    live = std::make_unique<mmvo::LiveTracking>(*tracker, lo);
    stamps.clear();
    accepted = 0;
    ROS_INFO_STREAM("mmvo_node: tracking with configuration '" << config.name << "', camera " << c.width << "x"
                                                               << c.height << " fx " << c.fx << " fy " << c.fy);
    if (!worker.joinable()) worker = std::thread([this] { RunWorker(); });
    for (const mmvo::ImuSample& sample : pending_imu) live->PushImu(sample);
    pending_imu.clear();
    if (pending) {
      auto [frame, stamp] = std::move(*pending);
      pending.reset();
      PushLocked(std::move(frame), stamp);
    }
  }

  // With `mu` held and the tracker running.
  void PushLocked(mmvo::RgbdFrame frame, const ros::Time& stamp) {
    const double t = frame.timestamp_s;
    if (frame.color.cols != camera->width || frame.color.rows != camera->height) {
      ROS_WARN_STREAM_THROTTLE(5.0, "mmvo_node: images are " << frame.color.cols << "x" << frame.color.rows
                                                             << " but the camera is " << camera->width << "x"
                                                             << camera->height << " (frame at " << Fixed(t, 6)
                                                             << " skipped)");
      return Skip("size");
    }
    std::string why;
    if (!live->PushFrame(std::move(frame), &why)) {
      ROS_WARN_STREAM_THROTTLE(5.0, "mmvo_node: frame at " << Fixed(t, 6) << " skipped: " << why);
      return Skip("stamp");
    }
    stamps.emplace_back(accepted++, stamp);
  }

  void RunWorker() {
    for (;;) {
      mmvo::LiveTracking* feed = nullptr;
      {
        const std::lock_guard<std::mutex> lock(mu);
        feed = live.get();
      }
      try {
        feed->Run([this](const mmvo::FrameResult* r, const mmvo::LiveFrameInfo& info) { OnResult(r, info); });
        return;  // closed: the node is shutting down
      } catch (const std::exception& e) {
        ROS_ERROR_STREAM("mmvo_node: the tracker stopped on an error: " << e.what()
                                                                        << "; starting again with a new origin");
      }
      if (shutting_down) return;
      const std::lock_guard<std::mutex> lock(mu);
      live.reset();
      StartTracker(*camera);
    }
  }

  // The header stamp of an accepted position; the last kKeptStamps stay known, so that a keyframe
  // chosen among earlier candidates (the two-stage selector) is published with its own stamp.
  static constexpr size_t kKeptStamps = 256;
  ros::Time StampOf(int position) {
    const std::lock_guard<std::mutex> lock(mu);
    while (stamps.size() > kKeptStamps && stamps.front().first < position) stamps.pop_front();
    for (auto it = stamps.rbegin(); it != stamps.rend(); ++it) {
      if (it->first == position) return it->second;
      if (it->first < position) break;
    }
    return ros::Time::now();
  }

  void OnResult(const mmvo::FrameResult* r, const mmvo::LiveFrameInfo& info) {
    const ros::Time stamp = StampOf(info.position);
    if (r == nullptr) {
      const std::lock_guard<std::mutex> lock(stats_mu);
      ++dropped;
      return;
    }
    std::string frame_id;
    {
      const std::lock_guard<std::mutex> lock(mu);
      frame_id = camera_frame;
    }
    const char* state_name = mmvo::ToString(r->state);
    if (r->link) link_pub.publish(LinkMessage(*r->link, stamp, params.origin_frame));
    if (r->HasPose()) {
      odom_pub.publish(OdometryMessage(*r, stamp, params.origin_frame, frame_id));
      if (tf) tf->sendTransform(TransformMessage(r->T_origin_cam, stamp, params.origin_frame, frame_id));
      if (r->new_keyframe_index == r->frame_index) {
        keyframe_pub.publish(
            PoseMessage(r->T_origin_cam, stamp, params.origin_frame, static_cast<uint32_t>(r->frame_index)));
      } else if (r->new_keyframe_index >= 0) {
        // An earlier candidate became the keyframe (two-stage selector): its pose as the tracker
        // keeps it (this callback runs on the tracking thread, between frames).
        const std::vector<mmvo::KeyframePose> keyframes = tracker->KeyframePoses();
        if (!keyframes.empty() && keyframes.back().frame_index == r->new_keyframe_index) {
          keyframe_pub.publish(PoseMessage(keyframes.back().T_origin_kf, StampOf(r->new_keyframe_index),
                                           params.origin_frame, static_cast<uint32_t>(r->new_keyframe_index)));
        }
      }
      if (trajectory) {
        trajectory->Write(r->origin_id, {StampSeconds(stamp), r->T_origin_cam});
      }
    }
    std_msgs::String s;
    s.data = std::string(state_name) + " " + std::to_string(r->origin_id) + " " + std::to_string(r->frame_index);
    state_pub.publish(s);
    const std::lock_guard<std::mutex> lock(stats_mu);
    ++frames;
    if (r->loss_event) ++lost;
    state = state_name;
    origin = r->origin_id;
    period.Add("latency", info.latency_ms);
    for (const auto& kv : r->stage_ms) period.Add(kv.first, kv.second);
    for (const std::string& stage : r->stages_run) ++period_runs[stage];
    period_scale_sum += r->feature_scale;
    last_budget_ms = r->budget_ms;
  }

  void OnInfo(const sensor_msgs::CameraInfoConstPtr& msg) {
    mmvo::CameraOptions c;
    const std::string error = CameraFromInfo(*msg, &c);
    const std::lock_guard<std::mutex> lock(mu);
    if (!error.empty()) {
      ROS_WARN_STREAM_THROTTLE(5.0, "mmvo_node: " << params.info_topic << ": " << error << " (message ignored)");
      return;
    }
    if (camera) {
      // A calibration that changes mid-stream is refused (the poses so far belong to the first
      // one): a warning for each new calibration, which CameraFromInfo has checked as the first.
      if (c != *camera && (!last_refused || c != *last_refused) && params.camera.empty()) {
        last_refused = c;
        ROS_WARN_STREAM("mmvo_node: " << params.info_topic << " changed (now " << c.width << "x" << c.height << " fx "
                                      << c.fx << " fy " << c.fy << " cx " << c.cx << " cy " << c.cy
                                      << "); the tracker keeps the calibration it started with");
      }
      return;
    }
    StartTracker(c);
  }

  void OnImu(const sensor_msgs::ImuConstPtr& msg) {
    const std::lock_guard<std::mutex> lock(mu);
    if (live) {
      live->PushImu(ImuFromMessage(*msg));
    } else {
      pending_imu.push_back(ImuFromMessage(*msg));
      if (pending_imu.size() > kPendingImu) pending_imu.pop_front();
    }
  }

  void OnImages(const sensor_msgs::ImageConstPtr& color, const sensor_msgs::ImageConstPtr& depth) {
    const double t = StampSeconds(color->header.stamp);
    mmvo::RgbdFrame frame;
    frame.timestamp_s = t;
    frame.depth_timestamp_s = StampSeconds(depth->header.stamp);
    std::string error = ColorFromMessage(*color, &frame.color);
    if (!error.empty()) {
      ROS_WARN_STREAM_THROTTLE(
          5.0, "mmvo_node: " << params.color_topic << " at " << Fixed(t, 6) << ": " << error << " (frame skipped)");
      return Skip("colour");
    }
    int invalid = 0;
    error = DepthFromMessage(*depth, &frame.depth_raw, &frame.depth_scale, &invalid);
    if (!error.empty()) {
      ROS_WARN_STREAM_THROTTLE(5.0, "mmvo_node: " << params.depth_topic << " at " << Fixed(frame.depth_timestamp_s, 6)
                                                  << ": " << error << " (frame skipped)");
      return Skip("depth");
    }
    if (frame.depth_raw.size() != frame.color.size()) {
      ROS_WARN_STREAM_THROTTLE(5.0, "mmvo_node: colour " << color->width << "x" << color->height << " and depth "
                                                         << depth->width << "x" << depth->height << " differ at "
                                                         << Fixed(t, 6)
                                                         << " (frame skipped; is depth aligned to colour?)");
      return Skip("size");
    }
    if (invalid > 0) {
      ROS_WARN_STREAM_THROTTLE(5.0, "mmvo_node: " << params.depth_topic << " at " << Fixed(frame.depth_timestamp_s, 6)
                                                  << ": " << invalid
                                                  << " depth pixel(s) infinite, negative or too far, "
                                                  << "read as no measurement");
    }
    if (cv::countNonZero(frame.depth_raw) == 0) {
      ROS_WARN_STREAM_THROTTLE(5.0, "mmvo_node: " << params.depth_topic << " at " << Fixed(frame.depth_timestamp_s, 6)
                                                  << ": no valid depth pixel (NaN or 0 everywhere; frame skipped)");
      return Skip("depth");
    }
    const std::lock_guard<std::mutex> lock(mu);
    if (camera_frame.empty()) camera_frame = params.camera_frame.empty() ? color->header.frame_id : params.camera_frame;
    if (camera_frame.empty()) camera_frame = "camera";
    if (!live) {
      if (pending) {
        ROS_WARN_STREAM_THROTTLE(5.0, "mmvo_node: no camera calibration yet: waiting for "
                                          << params.info_topic << " (frame at " << Fixed(pending->first.timestamp_s, 6)
                                          << " skipped; the newest waits)");
        Skip("camera");
      }
      pending.emplace(std::move(frame), color->header.stamp);
      return;
    }
    PushLocked(std::move(frame), color->header.stamp);
  }

  void PublishDiagnostics() {
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = ros::Time::now();
    diagnostic_msgs::DiagnosticStatus st;
    st.name = "mmvo_node: front-end";
    st.hardware_id = params.color_topic;
    const std::lock_guard<std::mutex> lock(stats_mu);
    st.level = state == "tracking" ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN;
    st.message = state + ", origin " + std::to_string(origin);
    st.values.push_back(Kv("frames", std::to_string(frames)));
    st.values.push_back(Kv("dropped_frames", std::to_string(dropped)));
    st.values.push_back(Kv("skipped_frames", std::to_string(skipped)));
    st.values.push_back(Kv("loss_events", std::to_string(lost)));
    const mmvo::TimingSummary l = period.Summary("latency");
    st.values.push_back(Kv("period_frames", std::to_string(l.count)));
    st.values.push_back(Kv("latency_mean_ms", Fixed(l.mean_ms)));
    st.values.push_back(Kv("latency_p95_ms", Fixed(l.p95_ms)));
    st.values.push_back(Kv("latency_max_ms", Fixed(l.max_ms)));
    for (const std::string& stage : period.Stages()) {
      if (stage == "latency") continue;
      st.values.push_back(Kv(stage + "_mean_ms", Fixed(period.Summary(stage).mean_ms)));
    }
    // The time budget's choices over the period (tracker.budget_ms; every detector on every frame without).
    st.values.push_back(Kv("budget_ms", Fixed(last_budget_ms)));
    st.values.push_back(Kv("feature_scale_mean", Fixed(l.count > 0 ? period_scale_sum / l.count : 1.0)));
    for (const auto& [stage, n] : period_runs) st.values.push_back(Kv("frames_with_" + stage, std::to_string(n)));
    period = mmvo::StageTimings();
    period_runs.clear();
    period_scale_sum = 0.0;
    array.status.push_back(st);
    diag_pub.publish(array);
  }
};

FrontEndNode::FrontEndNode(ros::NodeHandle nh, ros::NodeHandle pnh, const FrontEndParams& params)
    : impl_(std::make_unique<Impl>(nh, pnh, params)) {
  Impl& m = *impl_;
  params.Validate();
  const std::string config_file = mmvo::FindConfigFile(params.config);
  m.config = mmvo::LoadPipelineConfig(config_file);
  mmvo::ApplyConfigOverrides(params.overrides, &m.config);
  mmvo::CheckOutputPaths({{params.trajectory_out, "~trajectory_out"}},
                         {{config_file, "the configuration file (~config)"},
                          {params.camera, "the camera file (~camera)"},
                          {params.camera.empty() ? "" : mmvo::FindCameraFile(params.camera), "the camera (~camera)"}});
  if (!params.trajectory_out.empty()) {
    m.trajectory = std::make_unique<mmvo::TumTrajectoryWriter>(
        params.trajectory_out, "mmvo_node config=" + m.config.name + " (T_origin_cam; '# origin N' starts an origin)");
  }
  m.odom_pub = pnh.advertise<nav_msgs::Odometry>("odometry", 20);
  m.keyframe_pub = pnh.advertise<geometry_msgs::PoseStamped>("keyframe", 20);
  m.state_pub = pnh.advertise<std_msgs::String>("state", 5, true);
  m.link_pub = pnh.advertise<nav_msgs::Odometry>("origin_links", 20, true);  // latched: a late back-end gets the last
  m.diag_pub = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  if (params.publish_tf) m.tf = std::make_unique<tf2_ros::TransformBroadcaster>();

  if (!params.camera.empty()) {
    // A path to a directory or a device (/dev/zero) is refused as what it is, before it is read.
    const std::string kind = mmvo::NotARegularFile(params.camera);
    if (!kind.empty()) throw mmvo::IoError(params.camera, 0, "~camera " + kind);
    std::error_code ec;
    const std::string file =
        std::filesystem::exists(params.camera, ec) ? params.camera : mmvo::FindCameraFile(params.camera);
    if (file.empty())
      throw mmvo::ConfigError("~camera '" + params.camera + "': neither a file nor a camera in config/cameras/");
    mmvo::CameraImuOptions rig;
    if (mmvo::LoadCameraImu(file, &rig)) {
      m.config.tracker.imu.T_cam_imu = rig.T_cam_imu;
      m.config.tracker.imu.time_offset_s = rig.time_offset_s;
      mmvo::ApplyConfigOverrides(params.overrides, &m.config);
    }
    const std::lock_guard<std::mutex> lock(m.mu);
    m.StartTracker(mmvo::LoadCamera(file).options());
  }
  m.config.Validate();

  m.color_sub =
      std::make_unique<message_filters::Subscriber<sensor_msgs::Image>>(nh, params.color_topic, params.queue_size);
  m.depth_sub =
      std::make_unique<message_filters::Subscriber<sensor_msgs::Image>>(nh, params.depth_topic, params.queue_size);
  SyncPolicy policy(static_cast<uint32_t>(params.queue_size));
  policy.setMaxIntervalDuration(ros::Duration(params.sync_slop_s));
  // The policy as a const reference: otherwise the three-filter constructor template matches it.
  const SyncPolicy& policy_ref = policy;
  m.sync = std::make_unique<message_filters::Synchronizer<SyncPolicy>>(policy_ref, *m.color_sub, *m.depth_sub);
  m.sync->registerCallback(&Impl::OnImages, &m);
  if (params.camera.empty()) m.info_sub = nh.subscribe(params.info_topic, 2, &Impl::OnInfo, &m);
  if (!params.imu_topic.empty()) m.imu_sub = nh.subscribe(params.imu_topic, 2000, &Impl::OnImu, &m);
  m.diag_timer = nh.createTimer(ros::Duration(params.diagnostics_period_s),
                                [&m](const ros::TimerEvent&) { m.PublishDiagnostics(); });
  ROS_INFO_STREAM(
      "mmvo_node: colour " << params.color_topic << ", depth " << params.depth_topic << ", "
                           << (params.camera.empty() ? "camera_info " + params.info_topic : "camera " + params.camera)
                           << (params.imu_topic.empty() ? "" : ", IMU " + params.imu_topic) << ", policy "
                           << params.policy);
}

FrontEndNode::~FrontEndNode() {
  Impl& m = *impl_;
  m.shutting_down = true;
  m.sync.reset();
  m.color_sub.reset();
  m.depth_sub.reset();
  m.info_sub.shutdown();
  m.imu_sub.shutdown();
  m.diag_timer.stop();
  {
    const std::lock_guard<std::mutex> lock(m.mu);
    if (m.live) m.live->Close();
  }
  if (m.worker.joinable()) m.worker.join();
}

}  // namespace mmvo_ros
