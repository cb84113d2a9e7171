// Name -> factory tables of every feature stage. Each table is an immutable list local to its
// accessor (no registration side effects, no mutable global state): registering a stage means
// adding one line here and declaring its factory in factories.h.
#include <string>
#include <vector>

#include "features/factories.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

template <class Product, class Options>
struct Entry {
  const char* name;
  std::unique_ptr<Product> (*create)(const Options&);
};

template <class Product, class Options>
using Table = std::vector<Entry<Product, Options>>;

const Table<FeatureDetector, FeatureOptions>& Detectors() {
  static const Table<FeatureDetector, FeatureOptions> table{
      {"orb", internal::CreateOrbDetector},
      {"gftt", internal::CreateGfttDetector},
      {"censure", internal::CreateCensureDetector},
  };
  return table;
}

const Table<DescriptorExtractor, FeatureOptions>& Descriptors() {
  static const Table<DescriptorExtractor, FeatureOptions> table{
      {"rbrief", internal::CreateRbriefDescriptor},
  };
  return table;
}

const Table<LineDetector, FeatureOptions>& LineDetectors() {
  static const Table<LineDetector, FeatureOptions> table{
      {"lsd", internal::CreateLsdDetector},
  };
  return table;
}

const Table<LineDescriptorExtractor, FeatureOptions>& LineDescriptors() {
  static const Table<LineDescriptorExtractor, FeatureOptions> table{
      {"lbd", internal::CreateLbdDescriptor},
  };
  return table;
}

const Table<DescriptorMatcher, MatcherOptions>& Matchers() {
  static const Table<DescriptorMatcher, MatcherOptions> table{
      {"brute_force", internal::CreateBruteForceMatcher},
      {"flann_lsh", internal::CreateFlannLshMatcher},
      {"mih", internal::CreateMihMatcher},
  };
  return table;
}

template <class Product, class Options>
std::vector<std::string> NamesOf(const Table<Product, Options>& table) {
  std::vector<std::string> names;
  for (const auto& e : table) names.emplace_back(e.name);
  return names;
}

std::string Listing(const std::vector<std::string>& names) {
  if (names.empty()) return "registered: none";
  std::string s = "registered: ";
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

template <class Product, class Options>
std::unique_ptr<Product> CreateFrom(const Table<Product, Options>& table, const char* key, const char* kind,
                                    const std::string& name, const Options& options) {
  for (const auto& e : table) {
    if (name == e.name) return e.create(options);
  }
  throw ConfigError(std::string(key) + ": unknown " + kind + " '" + name + "' (" + Listing(NamesOf(table)) + ")");
}

}  // namespace

std::unique_ptr<FeatureDetector> CreateDetector(const std::string& name, const FeatureOptions& options) {
  return CreateFrom(Detectors(), "features.detectors", "detector", name, options);
}
std::vector<std::string> RegisteredDetectors() { return NamesOf(Detectors()); }

std::unique_ptr<DescriptorExtractor> CreateDescriptor(const std::string& name, const FeatureOptions& options) {
  return CreateFrom(Descriptors(), "features.descriptor", "descriptor", name, options);
}
std::vector<std::string> RegisteredDescriptors() { return NamesOf(Descriptors()); }

std::unique_ptr<LineDetector> CreateLineDetector(const std::string& name, const FeatureOptions& options) {
  return CreateFrom(LineDetectors(), "features.line_detectors", "line detector", name, options);
}
std::vector<std::string> RegisteredLineDetectors() { return NamesOf(LineDetectors()); }

std::unique_ptr<LineDescriptorExtractor> CreateLineDescriptor(const std::string& name, const FeatureOptions& options) {
  return CreateFrom(LineDescriptors(), "features.line_descriptor", "line descriptor", name, options);
}
std::vector<std::string> RegisteredLineDescriptors() { return NamesOf(LineDescriptors()); }

std::unique_ptr<DescriptorMatcher> CreateMatcher(const MatcherOptions& options) {
  options.Validate();
  return CreateFrom(Matchers(), "matcher.method", "matcher", options.method, options);
}
std::vector<std::string> RegisteredMatchers() { return NamesOf(Matchers()); }

}  // namespace mmvo

namespace mmvo {

void DescriptorExtractor::ComputeSets(const FrameImages& images,
                                      const std::vector<std::vector<cv::KeyPoint>*>& keypoints,
                                      const std::vector<cv::Mat*>& descriptors) {
  if (keypoints.size() != descriptors.size()) {
    throw InvalidInput(Name() + ": ComputeSets got " + std::to_string(keypoints.size()) + " keypoint sets and " +
                       std::to_string(descriptors.size()) + " outputs");
  }
  for (size_t i = 0; i < keypoints.size(); ++i) Compute(images, keypoints[i], descriptors[i]);
}

}  // namespace mmvo
