// The keyframe database: queries by origin and similarity in a fixed order, pose updates, and the
// memory bound (least used first, then oldest; never the newest).
#include "mmvo/reloc/keyframe_database.h"

#include <gtest/gtest.h>

#include "mmvo/core/error.h"
#include "mmvo/reloc/reloc_options.h"

namespace mmvo {
namespace {

// An entry with `points` point features and a one-number "place" (similarity: the product).
DatabaseKeyframe Entry(int id, int origin, float place, int points = 100) {
  DatabaseKeyframe e;
  e.id = id;
  e.origin = origin;
  e.place = cv::Mat(1, 1, CV_32F, cv::Scalar(place));
  e.descriptors = cv::Mat::zeros(points, 32, CV_8U);
  e.points_kf.assign(points, Vec3(0, 0, 1));
  e.octaves.assign(points, 0);
  return e;
}

double Product(const cv::Mat& a, const cv::Mat& b) { return a.at<float>(0) * b.at<float>(0); }

std::vector<int> Ids(const KeyframeDatabase& db, const std::vector<PlaceCandidate>& c) {
  std::vector<int> ids;
  for (const PlaceCandidate& p : c) ids.push_back(db.entries()[p.index].id);
  return ids;
}

TEST(KeyframeDatabase, QueryFiltersByOriginAndSimilarityMostSimilarFirst) {
  KeyframeDatabase db(64.0);
  EXPECT_TRUE(db.Query(cv::Mat(1, 1, CV_32F, cv::Scalar(1.f)), -1, 10, 0.0, Product).empty()) << "empty database";
  db.Add(Entry(10, 0, 0.5f));
  db.Add(Entry(20, 0, 0.9f));
  db.Add(Entry(30, 1, 0.95f));
  db.Add(Entry(40, 0, 0.9f));  // ties with 20: the newer first
  db.Add(Entry(50, 0, 0.1f));
  const cv::Mat q(1, 1, CV_32F, cv::Scalar(1.f));
  EXPECT_EQ(Ids(db, db.Query(q, 0, 10, 0.3, Product)), (std::vector<int>{40, 20, 10}));
  EXPECT_EQ(Ids(db, db.Query(q, -1, 2, 0.3, Product)), (std::vector<int>{30, 40}));
  EXPECT_EQ(Ids(db, db.Query(q, 1, 10, 0.3, Product)), (std::vector<int>{30}));
  EXPECT_TRUE(db.Query(q, 2, 10, 0.0, Product).empty());
  EXPECT_TRUE(db.SetPose(0, 20, Isometry3(Eigen::Translation3d(1, 2, 3))));
  EXPECT_FALSE(db.SetPose(1, 20, Isometry3::Identity())) << "keyframe 20 is origin 0's";
  EXPECT_DOUBLE_EQ(db.entries()[1].T_origin_kf.translation().y(), 2.0);
  // The same keyframe again replaces its entry.
  db.Add(Entry(20, 0, 0.2f));
  EXPECT_EQ(db.size(), 5u);
  EXPECT_EQ(Ids(db, db.Query(q, 0, 10, 0.3, Product)), (std::vector<int>{40, 10}));
}

TEST(KeyframeDatabase, StaysWithinItsMemoryBoundDroppingTheLeastUsedOldestFirst) {
  const size_t one = Entry(0, 0, 1.f, 1000).Bytes();
  KeyframeDatabase db(3.5 * one / (1024.0 * 1024.0));  // room for three entries
  for (int id = 0; id < 3; ++id) db.Add(Entry(id, 0, 1.f, 1000));
  EXPECT_EQ(db.size(), 3u);
  db.CountUse(0);  // keyframe 0 relocalised a frame: it outlives 1 and 2
  db.Add(Entry(3, 0, 1.f, 1000));
  db.Add(Entry(4, 0, 1.f, 1000));
  std::vector<int> ids;
  for (const DatabaseKeyframe& e : db.entries()) ids.push_back(e.id);
  EXPECT_EQ(ids, (std::vector<int>{0, 3, 4}));
  EXPECT_EQ(db.evicted(), 2);
  EXPECT_LE(db.Bytes(), static_cast<size_t>(3.5 * one));
  // Over 1,000 keyframes the memory stays flat at the bound.
  for (int id = 5; id < 1005; ++id) db.Add(Entry(id, 0, 1.f, 1000));
  EXPECT_EQ(db.size(), 3u);
  EXPECT_LE(db.Bytes(), static_cast<size_t>(3.5 * one));
  EXPECT_EQ(db.entries().back().id, 1004);
  // An entry larger than the bound is still kept, alone (the newest is never dropped).
  db.Add(Entry(2000, 0, 1.f, 10000));
  EXPECT_EQ(db.size(), 1u);
}

TEST(RelocOptions, ImpossibleValuesNameTheirKey) {
  RelocOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.max_candidates = 0;
  try {
    o.Validate();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.reloc.max_candidates"), std::string::npos) << e.what();
  }
  o = RelocOptions{};
  o.place.width = 1;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = RelocOptions{};
  o.max_memory_mb = 0.0;
  EXPECT_THROW(o.Validate(), ConfigError);
  o = RelocOptions{};
  o.place.method = "nope";
  EXPECT_THROW(o.Validate(), ConfigError);
}

}  // namespace
}  // namespace mmvo
