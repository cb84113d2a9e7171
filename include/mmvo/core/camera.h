// Pinhole camera with Brown–Conrady distortion (k1, k2, p1, p2, k3), as OpenCV defines it.
//
// Pixel coordinates: (u, v) with (0, 0) the centre of the top-left pixel. "Distorted" pixels are what
// the sensor records; "undistorted" pixels are where an ideal pinhole with the same K would image
// the point.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "mmvo/core/options.h"
#include "mmvo/core/pose.h"

namespace mmvo {

// Calibration as it appears in config/cameras/*.yaml (top-level key `camera`).
struct CameraOptions {
  std::string name = "unnamed";                             // human-readable camera name
  int width = 640;                                          // image width [px]
  int height = 480;                                         // image height [px]
  double fx = 525.0;                                        // focal length x [px]
  double fy = 525.0;                                        // focal length y [px]
  double cx = 319.5;                                        // principal point x [px]
  double cy = 239.5;                                        // principal point y [px]
  double skew = 0.0;                                        // axis skew [px]
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;  // Brown–Conrady coefficients
  double depth_scale = 5000.0;                              // raw depth units per metre (TUM 5000, RealSense 1000)
  // Rolling shutter: the colour image's rows are exposed one after another, top to bottom, the last
  // `readout_ms` after the first; 0 is a global shutter. The frame's timestamp is the exposure time
  // of the row at `timestamp_row` (a fraction of the height: 0 the top row, 0.5 the middle one).
  double readout_ms = 0.0;     // first-to-last row exposure delay [ms]
  double timestamp_row = 0.5;  // row the timestamp refers to, as a fraction of the height

  void Visit(OptionVisitor& v);
  // Throws ConfigError: the declared ranges, then plausibility against the image size (focal
  // lengths, principal point, a distortion a real lens gives, readout shorter than a frame period).
  void Validate() const;

  // Every field (a calibration that changes in any of them is another camera).
  bool operator==(const CameraOptions& o) const;
  bool operator!=(const CameraOptions& o) const { return !(*this == o); }
};

class PinholeCamera {
 public:
  PinholeCamera() : PinholeCamera(CameraOptions{}) {}
  explicit PinholeCamera(const CameraOptions& options);  // validates

  const CameraOptions& options() const { return options_; }
  int width() const { return options_.width; }
  int height() const { return options_.height; }
  double depth_scale() const { return options_.depth_scale; }
  bool HasDistortion() const { return has_distortion_; }
  bool HasRollingShutter() const { return options_.readout_ms > 0.0; }
  // Exposure time of the image row through pixel row coordinate v, relative to the frame's
  // timestamp [s]: 0 everywhere for a global shutter.
  double RowTimeOffset(double v) const {
    return ((v + 0.5) / options_.height - options_.timestamp_row) * options_.readout_ms * 1e-3;
  }

  // Camera-frame point (z > 0) -> distorted pixel. Returns false when z <= 0.
  bool Project(const Vec3& p_cam, Vec2* px) const;
  // Camera-frame point -> ideal (undistorted) pixel, no distortion applied.
  Vec2 ProjectUndistorted(const Vec3& p_cam) const;
  // Distorted pixel + depth along the optical axis (metres) -> camera-frame point.
  Vec3 BackProject(const Vec2& px_distorted, double depth_m) const;
  // Distorted pixel -> undistorted pixel (iterative inversion of the distortion model).
  Vec2 Undistort(const Vec2& px_distorted) const;
  // Undistorted pixel -> distorted pixel.
  Vec2 Distort(const Vec2& px_undistorted) const;
  // Distorted pixel -> undistorted normalised image coordinates (x/z, y/z of the viewing ray): what
  // the estimators' residuals are written in.
  Vec2 Normalise(const Vec2& px_distorted) const;
  bool InImage(const Vec2& px, double border_px = 0.0) const;

  // OpenCV forms, for cv::solvePnP and friends.
  cv::Matx33d K() const;
  cv::Mat DistCoeffs() const;  // 1x5 CV_64F (k1, k2, p1, p2, k3)

 private:
  Vec2 DistortNormalized(const Vec2& xn) const;
  Vec2 UndistortNormalized(const Vec2& xd) const;

  CameraOptions options_;
  bool has_distortion_ = false;
};

}  // namespace mmvo
