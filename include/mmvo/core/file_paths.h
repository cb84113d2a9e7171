// Checks of the paths a tool is given, before it reads or writes anything: a path to read must be
// a regular file (a directory, a device or a FIFO is refused at once, in those words), and an
// output must be neither an input of the run nor another output.
#pragma once

#include <string>
#include <vector>

namespace mmvo {

// "" for a regular file (or one that does not exist: the caller reports that in its own words),
// else what it is: "is a directory", "is a character device (such as /dev/zero), not a file",
// "is a FIFO (named pipe), not a file", ... (symbolic links followed).
std::string NotARegularFile(const std::string& path);

// Throws IoError "<path>: <what> not found" or "<path>: <what> is a directory" (NotARegularFile)
// unless `path` is an existing regular file.
void RequireRegularFile(const std::string& path, const std::string& what);

// A path with what it is, for messages: {"SEQ/rgb.txt", "the sequence's input file"},
// {"out.txt", "--out"}.
struct RolePath {
  std::string path;
  std::string role;
};

// Throws ConfigError when an output (empty paths skipped) is the same file as an input or as
// another output: the same resolved path (symbolic links, `.` and `..` resolved) or, for files
// that exist, the same device and inode (hard links). Outputs that are devices or pipes
// (/dev/null) may be shared by several outputs.
void CheckOutputPaths(const std::vector<RolePath>& outputs, const std::vector<RolePath>& inputs);

// True when `path` lies inside the folder `folder` (at any depth), both resolved as CheckOutputPaths
// resolves them; neither needs to exist. A folder is not inside itself.
bool IsInsideFolder(const std::string& path, const std::string& folder);

}  // namespace mmvo
