// The keyframe database: every keyframe of every origin of a run, kept beyond the local map's
// window for relocalisation — its place descriptor, and its depth-valid point features (descriptor,
// 3D point in the keyframe's camera frame, octave) — bounded in memory.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mmvo/core/pose.h"
#include "mmvo/features/types.h"

namespace mmvo {

struct DatabaseKeyframe {
  int id = -1;      // the keyframe's frame index
  int origin = -1;  // its coordinate origin
  double timestamp_s = 0.0;
  Isometry3 T_origin_kf = Isometry3::Identity();  // latest pose (bundle adjustment moves it)
  cv::Mat place;                                  // PlaceDescriptor::Describe of its image
  cv::Mat descriptors;                            // CV_8U, one row per point below
  std::vector<Vec3> points_kf;                    // [m], keyframe camera frame
  std::vector<int> octaves;
  std::vector<int> sets;            // per point: its point set (detector) in the keyframe's features
  std::vector<cv::Point2f> pixels;  // per point: its keypoint [px] (map reuse rebuilds the keyframe)
  int uses = 0;                     // successful relocalisations against it
  long serial = 0;                  // insertion order (the database's)

  size_t Bytes() const;  // its memory, approximately
};

// Which origins a query looks in: `only` (>= 0) or any (-1), less `except` (-1: none).
struct OriginFilter {
  OriginFilter(int only_origin = -1, int except_origin = -1) : only(only_origin), except(except_origin) {}  // NOLINT
  bool Accepts(int origin) const { return (only < 0 || origin == only) && origin != except; }
  int only;
  int except;
};

// Which keyframe, how similar.
struct PlaceCandidate {
  int index = -1;  // into KeyframeDatabase::entries()
  double similarity = 0.0;
};

class KeyframeDatabase {
 public:
  explicit KeyframeDatabase(double max_memory_mb);

  // Adds (or replaces, same origin and id) a keyframe; then drops the least used, oldest first,
  // while the database is above its memory bound (never the one just added).
  void Add(DatabaseKeyframe keyframe);
  // The keyframe's new pose; false when it is not (or no longer) kept.
  bool SetPose(int origin, int id, const Isometry3& T_origin_kf);
  // A successful relocalisation used it.
  void CountUse(size_t index);

  // The keyframes of the origins `origins` accepts whose similarity to `place` (`similarity`: the place
  // descriptor's measure) is at least `min_similarity`, most similar first (ties: newer first), at
  // most `max_results`.
  template <class Similarity>
  std::vector<PlaceCandidate> Query(const cv::Mat& place, OriginFilter origins, int max_results, double min_similarity,
                                    const Similarity& similarity) const;

  const std::vector<DatabaseKeyframe>& entries() const { return entries_; }
  size_t Bytes() const { return bytes_; }
  size_t size() const { return entries_.size(); }
  long evicted() const { return evicted_; }

 private:
  void SortAndTrim(std::vector<PlaceCandidate>* c, int max_results) const;

  size_t max_bytes_;
  std::vector<DatabaseKeyframe> entries_;
  size_t bytes_ = 0;
  long next_serial_ = 0;
  long evicted_ = 0;
};

template <class Similarity>
std::vector<PlaceCandidate> KeyframeDatabase::Query(const cv::Mat& place, OriginFilter origins, int max_results,
                                                    double min_similarity, const Similarity& similarity) const {
  std::vector<PlaceCandidate> out;
  for (size_t i = 0; i < entries_.size(); ++i) {
    const DatabaseKeyframe& e = entries_[i];
    if (!origins.Accepts(e.origin)) continue;
    const double s = similarity(place, e.place);
    if (s >= min_similarity) out.push_back({static_cast<int>(i), s});
  }
  SortAndTrim(&out, max_results);
  return out;
}

}  // namespace mmvo
