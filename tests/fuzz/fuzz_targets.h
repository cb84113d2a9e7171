// Fuzz targets: one per parser of untrusted input. Each takes arbitrary bytes, hands them to the
// parser as its file (or text), and accepts a result or an mmvo::Error; anything else (another
// exception, a crash, a sanitizer report, a hang) is a finding. The same functions serve the
// libFuzzer binaries (fuzz_main.cc, clang, ./scripts/check.sh) and the normal test suite, which
// replays every seed and every past finding (corpus_replay_test.cc).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mmvo::fuzz {

using FuzzFunction = int (*)(const uint8_t* data, size_t size);

struct FuzzTarget {
  const char* name;  // also the folder of its seeds (corpus/<name>/) and findings (regressions/<name>/)
  FuzzFunction run;
};

int TumList(const uint8_t* data, size_t size);          // TUM rgb.txt / depth.txt
int Trajectory(const uint8_t* data, size_t size);       // TUM trajectory, ground truth, IndoorMCD gt.txt
int Imu(const uint8_t* data, size_t size);              // imu.txt and TUM accelerometer.txt
int PipelineConfig(const uint8_t* data, size_t size);   // a configuration file, validation included
int ConfigOverride(const uint8_t* data, size_t size);   // --set KEY=VALUE lines
int CameraYaml(const uint8_t* data, size_t size);       // a camera file
int Png(const uint8_t* data, size_t size);              // the image loader's checks and decoding
int NanosecondNames(const uint8_t* data, size_t size);  // IndoorMCD <timestamp_ns>.png folders

const std::vector<FuzzTarget>& AllTargets();

// A scratch file (or folder) per process for the parsers that read paths, under $TMPDIR or /tmp.
std::string ScratchPath(const std::string& name);

}  // namespace mmvo::fuzz
