// Declare-once options.
//
// Every options struct lists its fields exactly once, in a `Visit(OptionVisitor&)` member:
//
//   struct RansacOptions {
//     int iterations = 200;            // RANSAC iterations
//     double max_error_px = 3.0;       // inlier threshold, pixels
//     void Visit(OptionVisitor& v) {
//       v.Field("iterations", &iterations, "RANSAC iterations", Range::AtLeast(1));
//       v.Field("max_error_px", &max_error_px, "inlier threshold [px]", Range::Positive());
//     }
//   };
//
// That one list drives YAML loading (unknown keys are errors), range validation (the error names
// the key path), dumping the effective configuration and printing it. Cross-field rules go into
// an optional `Validate()` called after loading. The range check is here (every module's Validate
// uses it); the YAML loaders and the dump are in mmvo/config/yaml_options.h.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace mmvo {

// Closed or open numeric interval a field must lie in.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;

  static Range Any() { return {}; }
  static Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range NonNegative() { return AtLeast(0.0); }
  static Range Closed(double lo, double hi) { return {lo, hi, false}; }
  static Range Fraction() { return Closed(0.0, 1.0); }

  bool Contains(double x) const { return (min_exclusive ? x > min : x >= min) && x <= max; }
  std::string Describe() const;
};

// Visits the fields of an options struct. Implementations read, check, dump or print them.
class OptionVisitor {
 public:
  virtual ~OptionVisitor() = default;
  virtual void Field(const char* key, int* value, const char* doc, Range range = {}) = 0;
  virtual void Field(const char* key, double* value, const char* doc, Range range = {}) = 0;
  virtual void Field(const char* key, bool* value, const char* doc) = 0;
  // `choices` empty: free text; otherwise the value must be one of them.
  virtual void Field(const char* key, std::string* value, const char* doc,
                     const std::vector<std::string>& choices = {}) = 0;
  virtual void Field(const char* key, std::vector<std::string>* value, const char* doc) = 0;
  // A nested group of fields (a YAML map).
  virtual void Section(const char* key, const std::function<void(OptionVisitor&)>& body) = 0;

  // Convenience for nested options structs with a Visit() member.
  template <class Options>
  void Nested(const char* key, Options* options) {
    Section(key, [options](OptionVisitor& v) { options->Visit(v); });
  }
};

using VisitFn = std::function<void(OptionVisitor&)>;

template <class Options>
VisitFn VisitOf(Options* options) {
  return [options](OptionVisitor& v) { options->Visit(v); };
}

// "prefix.key" ("key" without a prefix): how errors name an option.
std::string OptionKeyPath(const std::string& prefix, const char* key);
// "a, b, c": the registered names or valid values an error lists.
std::string JoinNames(const std::vector<std::string>& names);

// Checks every visited field against its range and choices; throws ConfigError naming the key as
// "<key_prefix>.<key>" (the prefix is the section's YAML path, e.g. "tracker.pnp").
void CheckRanges(const VisitFn& visit, const std::string& key_prefix = "");

}  // namespace mmvo
