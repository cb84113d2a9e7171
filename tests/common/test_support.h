// Helpers shared by the test binaries.
#pragma once

#include <string>

namespace mmvo::test {

// Root of the source tree (where CMakeLists.txt is).
std::string SourceDir();
// ../shared/data relative to the source tree; empty when it does not exist.
std::string SharedDataDir();
// A fresh empty directory under the build tree, unique per call ("tmp/<tag>-<n>").
std::string MakeTempDir(const std::string& tag);
// Writes `text` to `path` (creating parent folders).
void WriteFile(const std::string& path, const std::string& text);
// The whole file as text; empty when it cannot be read (the test's assertions then fail).
std::string ReadFile(const std::string& path);

}  // namespace mmvo::test
