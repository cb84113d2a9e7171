// Exact 2-nearest-neighbour search by Hamming distance. A plain popcount loop: on 500 x 500 rBRIEF
// descriptors it measured ~0.5 ms against ~2.3 ms for cv::BFMatcher::knnMatch(k=2), and ~0.3 ms with
// the 32-byte path below, provided the CPU's popcnt instruction is used. The build targets baseline x86-64 (no
// -mpopcnt), so the loop is compiled twice and the popcnt variant chosen at run time.
#include <cstdint>
#include <cstring>

#include "features/factories.h"
#include "features/match_selection.h"

namespace mmvo::internal {
namespace {

// Always inlined so that each caller below compiles it with its own instruction set.
__attribute__((always_inline)) inline int Hamming(const uint8_t* a, const uint8_t* b, int words, int bytes) {
  int d = 0;
  for (int w = 0; w < words; ++w) {
    uint64_t x, y;
    std::memcpy(&x, a + 8 * w, 8);
    std::memcpy(&y, b + 8 * w, 8);
    d += __builtin_popcountll(x ^ y);
  }
  for (int i = 8 * words; i < bytes; ++i) d += __builtin_popcount(static_cast<unsigned>(a[i] ^ b[i]));
  return d;
}

struct Best2 {
  int best = -1, d1 = INT32_MAX, d2 = INT32_MAX;
  void Add(int d, int s) {
    if (d < d1) {
      d2 = d1;
      d1 = d;
      best = s;
    } else if (d < d2) {
      d2 = d;
    }
  }
  void Store(int source_rows, Neighbours* n) const {
    n->best = best;
    n->best_distance = d1;
    n->second_distance = source_rows >= 2 ? d2 : -1;
  }
};

// Any row width.
__attribute__((always_inline)) inline void SearchRowsAnyWidth(const cv::Mat& source, const cv::Mat& target,
                                                              std::vector<Neighbours>* out) {
  const int bytes = source.cols, words = bytes / 8;
  out->assign(target.rows, Neighbours{});
  for (int t = 0; t < target.rows; ++t) {
    const uint8_t* q = target.ptr<uint8_t>(t);
    Best2 best;
    for (int s = 0; s < source.rows; ++s) best.Add(Hamming(q, source.ptr<uint8_t>(s), words, bytes), s);
    best.Store(source.rows, &(*out)[t]);
  }
}

// Hamming distance of two 32-byte rows held as four words.
__attribute__((always_inline)) inline int Hamming256(const uint64_t* a, const uint64_t* x) {
  return __builtin_popcountll(a[0] ^ x[0]) + __builtin_popcountll(a[1] ^ x[1]) + __builtin_popcountll(a[2] ^ x[2]) +
         __builtin_popcountll(a[3] ^ x[3]);
}

// 32-byte rows (rBRIEF, LBD), two targets per pass over the sources: the targets' words stay in
// registers and each source row is loaded once for both. Measured on 500 x 500 rows: ~0.30 ms
// against ~0.48 ms for the any-width loop (whose runtime word count keeps it from unrolling).
__attribute__((always_inline)) inline void SearchRows32(const cv::Mat& source, const cv::Mat& target,
                                                        std::vector<Neighbours>* out) {
  out->assign(target.rows, Neighbours{});
  const auto load = [](const uint8_t* p, uint64_t* w) {
    for (int k = 0; k < 4; ++k) std::memcpy(&w[k], p + 8 * k, 8);
  };
  int t = 0;
  for (; t + 1 < target.rows; t += 2) {
    uint64_t a[4], b[4];
    load(target.ptr<uint8_t>(t), a);
    load(target.ptr<uint8_t>(t + 1), b);
    Best2 ba, bb;
    for (int s = 0; s < source.rows; ++s) {
      uint64_t x[4];
      load(source.ptr<uint8_t>(s), x);
      ba.Add(Hamming256(a, x), s);
      bb.Add(Hamming256(b, x), s);
    }
    ba.Store(source.rows, &(*out)[t]);
    bb.Store(source.rows, &(*out)[t + 1]);
  }
  for (; t < target.rows; ++t) {
    uint64_t a[4];
    load(target.ptr<uint8_t>(t), a);
    Best2 ba;
    for (int s = 0; s < source.rows; ++s) {
      uint64_t x[4];
      load(source.ptr<uint8_t>(s), x);
      ba.Add(Hamming256(a, x), s);
    }
    ba.Store(source.rows, &(*out)[t]);
  }
}

__attribute__((always_inline)) inline void Search(const cv::Mat& source, const cv::Mat& target,
                                                  std::vector<Neighbours>* out) {
  if (source.cols == 32) {
    SearchRows32(source, target, out);
  } else {
    SearchRowsAnyWidth(source, target, out);
  }
}

void SearchBaseline(const cv::Mat& source, const cv::Mat& target, std::vector<Neighbours>* out) {
  Search(source, target, out);
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
__attribute__((target("popcnt"))) void SearchPopcnt(const cv::Mat& source, const cv::Mat& target,
                                                    std::vector<Neighbours>* out) {
  Search(source, target, out);
}
bool HavePopcnt() { return __builtin_cpu_supports("popcnt"); }
#else
void SearchPopcnt(const cv::Mat& source, const cv::Mat& target, std::vector<Neighbours>* out) {
  Search(source, target, out);
}
bool HavePopcnt() { return true; }  // other targets expand the builtin natively
#endif

// Thread safety: Match() is const and keeps no scratch state, so it may run concurrently;
// SetSource() must not run concurrently with anything else on the instance.
class BruteForceMatcher final : public DescriptorMatcher {
 public:
  explicit BruteForceMatcher(const MatcherOptions& options)
      : options_(options), search_(HavePopcnt() ? SearchPopcnt : SearchBaseline) {}
  std::string Name() const override { return "brute_force"; }

  void SetSource(const cv::Mat& source_descriptors) override {
    CheckBinaryDescriptors(source_descriptors, "brute_force SetSource");
    source_ = source_descriptors.clone();
  }

  std::vector<FeatureMatch> Match(const cv::Mat& target_descriptors) const override {
    CheckBinaryDescriptors(target_descriptors, "brute_force Match");
    CheckSameWidth(source_, target_descriptors, "brute_force Match");
    if (source_.empty() || target_descriptors.empty()) return {};
    std::vector<Neighbours> neighbours;
    search_(source_, target_descriptors, &neighbours);
    return SelectMatches(neighbours, source_.rows, options_);
  }

 private:
  MatcherOptions options_;
  void (*search_)(const cv::Mat&, const cv::Mat&, std::vector<Neighbours>*);
  cv::Mat source_;
};

}  // namespace

std::unique_ptr<DescriptorMatcher> CreateBruteForceMatcher(const MatcherOptions& options) {
  return std::make_unique<BruteForceMatcher>(options);
}

}  // namespace mmvo::internal
