#include "mmvo/core/options.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mmvo/core/error.h"

namespace mmvo {

std::string JoinNames(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string OptionKeyPath(const std::string& prefix, const char* key) {
  return prefix.empty() ? std::string(key) : prefix + "." + key;
}

std::string Range::Describe() const {
  std::ostringstream os;
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    os << "in " << (min_exclusive ? "(" : "[") << min << ", " << max << "]";
  } else if (has_min) {
    os << (min_exclusive ? "> " : ">= ") << min;
  } else if (has_max) {
    os << "<= " << max;
  } else {
    os << "any number";
  }
  return os.str();
}

namespace {

// Checks values already in memory against their declared ranges and choices.
class RangeChecker final : public OptionVisitor {
 public:
  explicit RangeChecker(std::string prefix) : prefix_(std::move(prefix)) {}
  void Field(const char* key, int* value, const char*, Range range) override { Check(key, *value, range); }
  void Field(const char* key, double* value, const char*, Range range) override {
    if (!std::isfinite(*value)) Fail(key, "must be finite");
    Check(key, *value, range);
  }
  void Field(const char*, bool*, const char*) override {}
  void Field(const char* key, std::string* value, const char*, const std::vector<std::string>& choices) override {
    if (!choices.empty() && std::find(choices.begin(), choices.end(), *value) == choices.end()) {
      Fail(key, "unknown value '" + *value + "'; valid values: " + JoinNames(choices));
    }
  }
  void Field(const char*, std::vector<std::string>*, const char*) override {}
  void Section(const char* key, const std::function<void(OptionVisitor&)>& body) override {
    RangeChecker sub(OptionKeyPath(prefix_, key));
    body(sub);
  }

 private:
  [[noreturn]] void Fail(const char* key, const std::string& what) const {
    throw ConfigError(OptionKeyPath(prefix_, key) + ": " + what);
  }
  void Check(const char* key, double x, const Range& range) const {
    if (!range.Contains(x)) {
      std::ostringstream os;
      os << "must be " << range.Describe() << ", got " << x;
      Fail(key, os.str());
    }
  }
  std::string prefix_;
};

}  // namespace

void CheckRanges(const VisitFn& visit, const std::string& key_prefix) {
  RangeChecker checker(key_prefix);
  visit(checker);
}

}  // namespace mmvo
