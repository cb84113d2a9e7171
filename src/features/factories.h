// Factory functions of the concrete stages, one per implementation file; registry.cc maps the
// registry names to them. Internal to libmmvo.
#pragma once

#include <memory>

#include "mmvo/features/descriptor.h"
#include "mmvo/features/detector.h"
#include "mmvo/features/extractor.h"
#include "mmvo/features/line_detector.h"
#include "mmvo/features/matcher.h"

namespace mmvo::internal {

std::unique_ptr<FeatureDetector> CreateOrbDetector(const FeatureOptions& options);           // orb_detector.cc
std::unique_ptr<FeatureDetector> CreateGfttDetector(const FeatureOptions& options);          // gftt_detector.cc
std::unique_ptr<FeatureDetector> CreateCensureDetector(const FeatureOptions& options);       // censure_detector.cc
std::unique_ptr<DescriptorExtractor> CreateRbriefDescriptor(const FeatureOptions& options);  // rbrief_descriptor.cc

std::unique_ptr<DescriptorMatcher> CreateBruteForceMatcher(const MatcherOptions& options);  // brute_force_matcher.cc
std::unique_ptr<DescriptorMatcher> CreateFlannLshMatcher(const MatcherOptions& options);    // flann_lsh_matcher.cc

std::unique_ptr<LineDetector> CreateLsdDetector(const FeatureOptions& options);               // lsd_detector.cc
std::unique_ptr<LineDescriptorExtractor> CreateLbdDescriptor(const FeatureOptions& options);  // lbd_descriptor.cc
std::unique_ptr<DescriptorMatcher> CreateMihMatcher(const MatcherOptions& options);           // line_mih_matcher.cc

}  // namespace mmvo::internal
