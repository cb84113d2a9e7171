// Test helper for the two-host test: subscribes to mmvo_node's odometry and /diagnostics, writes
// every pose as a TUM line (stamps as header stamps) and ends after EXPECTED poses, after IDLE_S
// seconds without one (once the first came), or after TIMEOUT_S. Prints `connected` once the
// odometry topic has a publisher and, at the end, what it received and the node's last diagnostics.
//   mmvo_test_odometry_recorder TOPIC OUT.txt EXPECTED TIMEOUT_S [IDLE_S]
#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "mmvo_ros/message_conversion.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "mmvo_odometry_recorder", ros::init_options::AnonymousName);
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s TOPIC OUT.txt EXPECTED TIMEOUT_S [IDLE_S]\n", argv[0]);
    return 2;
  }
  const std::string topic = argv[1];
  std::FILE* out = std::fopen(argv[2], "w");
  if (out == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", argv[2]);
    return 2;
  }
  const int expected = std::atoi(argv[3]);
  const double timeout_s = std::atof(argv[4]);
  const double idle_s = argc > 5 ? std::atof(argv[5]) : 10.0;
  ros::NodeHandle nh;
  int received = 0;
  ros::WallTime last = ros::WallTime::now();
  std::map<std::string, std::string> diagnostics;
  ros::Subscriber odom = nh.subscribe<nav_msgs::Odometry>(topic, 1000, [&](const nav_msgs::OdometryConstPtr& m) {
    const auto& p = m->pose.pose;
    std::fprintf(out, "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", mmvo_ros::StampSeconds(m->header.stamp),
                 p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z,
                 p.orientation.w);
    std::fflush(out);
    ++received;
    last = ros::WallTime::now();
  });
  ros::Subscriber diag = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& a) {
        for (const auto& status : a->status) {
          if (status.name.find("mmvo_node") == std::string::npos) continue;
          // Counts always; latency only from periods that had frames (an idle second reports 0).
          bool busy = false;
          for (const auto& kv : status.values) busy = busy || (kv.key == "period_frames" && kv.value != "0");
          for (const auto& kv : status.values) {
            if (busy || kv.key.rfind("latency", 0) != 0) diagnostics[kv.key] = kv.value;
          }
        }
      });
  const ros::WallTime start = ros::WallTime::now();
  bool connected = false;
  ros::WallRate rate(200.0);
  while (ros::ok()) {
    ros::spinOnce();
    if (!connected && odom.getNumPublishers() > 0) {
      connected = true;
      std::printf("connected\n");
      std::fflush(stdout);
    }
    const ros::WallTime now = ros::WallTime::now();
    if (received >= expected) break;
    if ((now - start).toSec() > timeout_s) break;
    if (received > 0 && (now - last).toSec() > idle_s) break;
    rate.sleep();
  }
  // The node's diagnostics of the run's end (published every second).
  const ros::WallTime wait_diag = ros::WallTime::now();
  while (ros::ok() && (ros::WallTime::now() - wait_diag).toSec() < 1.5) {
    ros::spinOnce();
    rate.sleep();
  }
  std::fclose(out);
  std::printf(
      "received %d of %d poses; node: frames %s, dropped %s, skipped %s, latency mean %s ms, p95 %s ms, max %s ms\n",
      received, expected, diagnostics["frames"].c_str(), diagnostics["dropped_frames"].c_str(),
      diagnostics["skipped_frames"].c_str(), diagnostics["latency_mean_ms"].c_str(),
      diagnostics["latency_p95_ms"].c_str(), diagnostics["latency_max_ms"].c_str());
  return received > 0 ? 0 : 1;
}
