#include "mmvo/core/file_paths.h"

#include <sys/stat.h>

#include <filesystem>
#include <map>
#include <utility>

#include "mmvo/core/error.h"

namespace mmvo {

namespace fs = std::filesystem;

std::string NotARegularFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISDIR(st.st_mode)) return "is a directory";
  if (S_ISCHR(st.st_mode)) return "is a character device (such as /dev/zero), not a file";
  if (S_ISBLK(st.st_mode)) return "is a block device, not a file";
  if (S_ISFIFO(st.st_mode)) return "is a FIFO (named pipe), not a file";
  if (S_ISSOCK(st.st_mode)) return "is a socket, not a file";
  return "is not a regular file";
}

void RequireRegularFile(const std::string& path, const std::string& what) {
  const std::string kind = NotARegularFile(path);
  if (!kind.empty()) throw IoError(path, 0, what + " " + kind);
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(path, 0, what + " not found");
}

namespace {

struct FileId {
  bool exists = false;
  bool regular = false;
  std::pair<dev_t, ino_t> inode{};
  std::string resolved;  // the path with symbolic links, `.` and `..` resolved
};

FileId Identify(const std::string& path) {
  FileId id;
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(path, ec), ec);
  id.resolved = ec ? fs::absolute(path).lexically_normal().string() : resolved.string();
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.regular = S_ISREG(st.st_mode) || S_ISDIR(st.st_mode);
    id.inode = {st.st_dev, st.st_ino};
  }
  return id;
}

std::string Describe(const RolePath& p) { return p.role + " '" + p.path + "'"; }

}  // namespace

void CheckOutputPaths(const std::vector<RolePath>& outputs, const std::vector<RolePath>& inputs) {
  std::map<std::pair<dev_t, ino_t>, const RolePath*> input_inodes;
  std::map<std::string, const RolePath*> input_paths;
  for (const RolePath& in : inputs) {
    if (in.path.empty()) continue;
    const FileId id = Identify(in.path);
    if (id.exists) input_inodes.emplace(id.inode, &in);
    input_paths.emplace(id.resolved, &in);
  }
  std::vector<std::pair<FileId, const RolePath*>> seen;
  for (const RolePath& out : outputs) {
    if (out.path.empty()) continue;
    const FileId id = Identify(out.path);
    const RolePath* input = nullptr;
    if (id.exists && input_inodes.count(id.inode)) input = input_inodes[id.inode];
    if (input == nullptr && input_paths.count(id.resolved)) input = input_paths[id.resolved];
    if (input != nullptr) {
      throw ConfigError(Describe(out) + " is " + Describe(*input) +
                        (out.path == input->path ? "" : " (the same file)") +
                        ": an output never replaces an input; nothing was written");
    }
    const bool shareable = id.exists && !id.regular;  // /dev/null, a pipe
    if (shareable) continue;
    for (const auto& [other_id, other] : seen) {
      if (other_id.resolved == id.resolved || (id.exists && other_id.exists && other_id.inode == id.inode)) {
        throw ConfigError(Describe(out) + " and " + Describe(*other) +
                          " are the same file: two outputs would overwrite each other; nothing was written");
      }
    }
    seen.emplace_back(id, &out);
  }
}

bool IsInsideFolder(const std::string& path, const std::string& folder) {
  const std::string inside = Identify(folder).resolved + "/";
  return Identify(path).resolved.compare(0, inside.size(), inside) == 0;
}

}  // namespace mmvo
