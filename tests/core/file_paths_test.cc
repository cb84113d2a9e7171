// Output paths against inputs and each other, and the refusal of paths that are not regular files.
#include "mmvo/core/file_paths.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "common/test_support.h"
#include "mmvo/core/error.h"

namespace mmvo {
namespace {

std::string ConfigMessage(const std::vector<RolePath>& outputs, const std::vector<RolePath>& inputs) {
  try {
    CheckOutputPaths(outputs, inputs);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckOutputPaths, AnOutputThatIsAnInputByPathSymlinkDotsOrHardLinkIsRefused) {
  const std::string dir = test::MakeTempDir("paths");
  test::WriteFile(dir + "/seq/rgb.txt", "x\n");
  std::filesystem::create_directory(dir + "/seq/rgb");
  std::filesystem::create_symlink(dir + "/seq/rgb.txt", dir + "/link.txt");
  ASSERT_EQ(::link((dir + "/seq/rgb.txt").c_str(), (dir + "/hard.txt").c_str()), 0);
  const std::vector<RolePath> inputs = {{dir + "/seq/rgb.txt", "the sequence's input file"}};
  for (const std::string& out :
       {dir + "/seq/rgb.txt", dir + "/seq/./rgb/../rgb.txt", dir + "/link.txt", dir + "/hard.txt"}) {
    const std::string e = ConfigMessage({{out, "--out"}}, inputs);
    EXPECT_NE(e.find("--out '" + out + "' is the sequence's input file"), std::string::npos) << e;
    EXPECT_NE(e.find("nothing was written"), std::string::npos) << e;
  }
  EXPECT_EQ(ConfigMessage({{dir + "/traj.txt", "--out"}, {"", "--json"}}, inputs), "");
}

TEST(CheckOutputPaths, TwoOutputsInOneFileAreRefusedButDevicesMayBeShared) {
  const std::string dir = test::MakeTempDir("paths");
  const std::string e = ConfigMessage({{dir + "/f", "--out"}, {dir + "/./f", "--json"}}, {});
  EXPECT_NE(e.find("--json '" + dir + "/./f' and --out '" + dir + "/f' are the same file"), std::string::npos) << e;
  EXPECT_EQ(ConfigMessage({{"/dev/null", "--out"}, {"/dev/null", "--json"}}, {}), "");
}

TEST(IsInsideFolder, ResolvesLinksAndDotsAndNeedsNoFile) {
  const std::string dir = test::MakeTempDir("paths");
  std::filesystem::create_directory(dir + "/out");
  std::filesystem::create_directory_symlink(dir + "/out", dir + "/alias");
  EXPECT_TRUE(IsInsideFolder(dir + "/out/cfg.yaml", dir + "/out"));
  EXPECT_TRUE(IsInsideFolder(dir + "/alias/deep/cfg.yaml", dir + "/out"));
  EXPECT_TRUE(IsInsideFolder(dir + "/other/../out/cfg.yaml", dir + "/./out"));
  EXPECT_TRUE(IsInsideFolder(dir + "/new/cfg.yaml", dir + "/new"));  // neither exists yet
  EXPECT_FALSE(IsInsideFolder(dir + "/out", dir + "/out"));
  EXPECT_FALSE(IsInsideFolder(dir + "/outside.yaml", dir + "/out"));
  EXPECT_FALSE(IsInsideFolder(dir + "/out2/cfg.yaml", dir + "/out"));  // a prefix of the name is not a folder
}

TEST(NotARegularFile, NamesDirectoriesDevicesAndFifos) {
  const std::string dir = test::MakeTempDir("paths");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0600), 0);
  test::WriteFile(dir + "/file", "x");
  EXPECT_EQ(NotARegularFile(dir), "is a directory");
  EXPECT_NE(NotARegularFile("/dev/zero").find("character device"), std::string::npos);
  EXPECT_NE(NotARegularFile(dir + "/fifo").find("FIFO"), std::string::npos);
  EXPECT_EQ(NotARegularFile(dir + "/file"), "");
  EXPECT_EQ(NotARegularFile(dir + "/missing"), "");
  try {
    RequireRegularFile(dir, "configuration file");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("configuration file is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RequireRegularFile(dir + "/missing", "x"), IoError);
}

}  // namespace
}  // namespace mmvo
