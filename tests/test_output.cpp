// Atomic outputs (src/output.cpp).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>

#include "command_runner.hpp"
#include "tpdm/error.hpp"
#include "tpdm/output.hpp"

using namespace tpdm;
using namespace tpdm::test;

TEST(Output, ReplacesAtomicallyKeepsPermissionsAndFollowsLinks) {
  TempDir dir;
  const std::string path = dir.write("a.txt", "old");
  ::chmod(path.c_str(), 0640);
  write_file_atomic(path, "new contents");
  EXPECT_EQ(read_bytes(path), "new contents");
  struct stat st {};
  ::stat(path.c_str(), &st);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  std::filesystem::create_symlink(path, dir.file("link.txt"));
  write_file_atomic(dir.file("link.txt"), "through the link");
  EXPECT_TRUE(std::filesystem::is_symlink(dir.file("link.txt")));
  EXPECT_EQ(read_bytes(path), "through the link");
  EXPECT_TRUE(files_containing(dir.file(""), ".tpdm-").empty());
}

TEST(Output, AFailureLeavesTheTargetAsItWas) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("d"));
  EXPECT_THROW(write_file_atomic(dir.file("d"), "x"), Error);  // a directory
  EXPECT_THROW(write_file_atomic(dir.file("no/such/folder/f.txt"), "x"), Error);
  try {
    write_file_atomic(dir.file("no/such/folder/f.txt"), "x");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::output);
    EXPECT_NE(std::string(e.what()).find("f.txt: cannot write"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(files_containing(dir.file(""), ".tpdm-").empty());
}

TEST(Output, SameFileSeesLinksAndDotsAndHardLinks) {
  TempDir dir;
  const std::string a = dir.write("a.off", "x");
  std::filesystem::create_symlink(a, dir.file("s.off"));
  std::filesystem::create_hard_link(a, dir.file("h.off"));
  EXPECT_TRUE(same_file(a, dir.file("s.off")));
  EXPECT_TRUE(same_file(a, dir.file("h.off")));
  EXPECT_TRUE(same_file(a, dir.file("./a.off")));
  EXPECT_FALSE(same_file(a, dir.write("b.off", "x")));
  EXPECT_FALSE(same_file(a, dir.file("missing.off")));
  EXPECT_FALSE(same_file("-", "-"));
}
