// MMVO — multi-modal RGB-D visual odometry. Include this to drive the tracker from another program:
//
//   #include <mmvo/mmvo.h>
//
//   const mmvo::PipelineConfig config = mmvo::LoadPipelineConfig("full");     // config/full.yaml
//   mmvo::Tracker tracker(config.tracker, mmvo::LoadCamera("tum_fr1.yaml"));
//   auto reader = mmvo::OpenSequence("rgbd_dataset_freiburg1_xyz", config.dataset, 5000.0);
//   mmvo::RgbdFrame frame;
//   while (reader->Next(&frame).status != mmvo::ReadStatus::kEnd) {
//     const mmvo::FrameResult r = tracker.Track(frame);      // pose T_origin_cam, state, origin id
//   }
//
// From a live driver (camera SDK or ROS callbacks), with the real-time arrangement:
//
//   mmvo::LiveTracking live(tracker, mmvo::LiveOptions{});        // policy "latest": drop, never queue
//   std::thread worker([&] {
//     live.Run([](const mmvo::FrameResult* r, const mmvo::LiveFrameInfo& info) {
//       if (r && r->HasPose()) Publish(info.timestamp_s, r->T_origin_cam);   // your output
//     });
//   });
//   ... in the driver's callbacks: live.PushFrame(frame); live.PushImu(sample);
//   live.Close(); worker.join();
//
// Transforms are named T_target_source; T_origin_cam is the camera-to-origin pose.
#pragma once

#include "mmvo/core/camera.h"
#include "mmvo/core/error.h"
#include "mmvo/core/frame.h"
#include "mmvo/core/pose.h"
#include "mmvo/io/camera_file.h"
#include "mmvo/io/dataset.h"
#include "mmvo/io/sequence.h"
#include "mmvo/io/trajectory_io.h"
#include "mmvo/pipeline/imu_feed.h"
#include "mmvo/pipeline/live.h"
#include "mmvo/pipeline/pipeline_config.h"
#include "mmvo/tracking/tracker.h"
