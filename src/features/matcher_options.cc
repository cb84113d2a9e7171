#include "mmvo/core/options.h"
#include "mmvo/features/matcher.h"

namespace mmvo {

void FlannLshOptions::Visit(OptionVisitor& v) {
  v.Field("table_number", &table_number, "hash tables", Range::Closed(1, 64));
  // FLANN stores a bucket key in 32 bits.
  v.Field("key_size", &key_size, "hash key length [bits]", Range::Closed(1, 32));
  v.Field("multi_probe_level", &multi_probe_level, "neighbouring buckets probed", Range::Closed(0, 4));
  v.Field("seed", &seed, "seed of the hash functions", Range::NonNegative());
}

void MatcherOptions::Visit(OptionVisitor& v) {
  v.Field("method", &method, "matching method", RegisteredMatchers());
  v.Field("ratio", &ratio, "ratio test threshold best/second best", Range{0.0, 1.0, true});
  v.Field("max_distance", &max_distance, "largest accepted Hamming distance [bits]", Range::NonNegative());
  v.Field("unique_source", &unique_source, "keep only the best target per source feature");
  v.Nested("flann_lsh", &flann_lsh);
}

void MatcherOptions::Validate() const {
  MatcherOptions copy = *this;
  CheckRanges(VisitOf(&copy), "matcher");
}

}  // namespace mmvo
