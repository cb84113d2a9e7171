#include "mmvo/features/line_matcher.h"

#include "mmvo/core/options.h"

namespace mmvo {

std::unique_ptr<DescriptorMatcher> CreateLineMatcher(const MatcherOptions& options) {
  // Checked here under the section's own name; CreateMatcher then repeats the check as `matcher`.
  MatcherOptions copy = options;
  CheckRanges(VisitOf(&copy), "line_matcher");
  return CreateMatcher(options);
}

}  // namespace mmvo
