#include "mmvo/reloc/keyframe_database.h"

#include <algorithm>

namespace mmvo {

size_t DatabaseKeyframe::Bytes() const {
  return sizeof(*this) + place.total() * place.elemSize() + descriptors.total() * descriptors.elemSize() +
         points_kf.capacity() * sizeof(Vec3) + octaves.capacity() * sizeof(int) + sets.capacity() * sizeof(int) +
         pixels.capacity() * sizeof(cv::Point2f);
}

KeyframeDatabase::KeyframeDatabase(double max_memory_mb)
    : max_bytes_(static_cast<size_t>(max_memory_mb * 1024.0 * 1024.0)) {}

void KeyframeDatabase::Add(DatabaseKeyframe keyframe) {
  const auto same = std::find_if(entries_.begin(), entries_.end(), [&](const DatabaseKeyframe& e) {
    return e.origin == keyframe.origin && e.id == keyframe.id;
  });
  if (same != entries_.end()) {
    bytes_ -= same->Bytes();
    entries_.erase(same);
  }
  keyframe.serial = next_serial_++;
  bytes_ += keyframe.Bytes();
  entries_.push_back(std::move(keyframe));
  // Over the bound: the least used goes first, the oldest among them; never the newest.
  while (bytes_ > max_bytes_ && entries_.size() > 1) {
    const auto victim = std::min_element(entries_.begin(), entries_.end() - 1,
                                         [](const DatabaseKeyframe& a, const DatabaseKeyframe& b) {
                                           return a.uses != b.uses ? a.uses < b.uses : a.serial < b.serial;
                                         });
    bytes_ -= victim->Bytes();
    entries_.erase(victim);
    ++evicted_;
  }
}

bool KeyframeDatabase::SetPose(int origin, int id, const Isometry3& T_origin_kf) {
  for (DatabaseKeyframe& e : entries_) {
    if (e.origin == origin && e.id == id) {
      e.T_origin_kf = T_origin_kf;
      return true;
    }
  }
  return false;
}

void KeyframeDatabase::CountUse(size_t index) {
  if (index < entries_.size()) ++entries_[index].uses;
}

void KeyframeDatabase::SortAndTrim(std::vector<PlaceCandidate>* c, int max_results) const {
  std::sort(c->begin(), c->end(), [&](const PlaceCandidate& a, const PlaceCandidate& b) {
    if (a.similarity != b.similarity) return a.similarity > b.similarity;
    return entries_[a.index].serial > entries_[b.index].serial;
  });
  if (max_results >= 0 && static_cast<int>(c->size()) > max_results) c->resize(max_results);
}

}  // namespace mmvo
