#include "trigrasp/atomic_write.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "trigrasp/error.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

// A fresh folder for the running test case.
fs::path Folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / "trigrasp_atomic_write" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The names in the folder, so that a left-over temporary shows.
std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(WriteFileAtomically, WritesAndReplaces) {
  const fs::path dir = Folder();
  const std::string path = (dir / "out.txt").string();
  WriteFileAtomically(path, std::string("first\n"));
  EXPECT_EQ(Slurp(path), "first\n");
  WriteFileAtomically(path, [](std::ostream& out) { out << "second " << 2 << "\n"; });
  EXPECT_EQ(Slurp(path), "second 2\n");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out.txt"});
}

TEST(WriteFileAtomically, AFailingWriterKeepsTheOldFileAndNoTemporary) {
  const fs::path dir = Folder();
  const std::string path = (dir / "out.txt").string();
  WriteFileAtomically(path, std::string("old\n"));
  EXPECT_THROW(WriteFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("stopped");
                                   }),
               std::runtime_error);
  EXPECT_EQ(Slurp(path), "old\n");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out.txt"});
}

TEST(WriteFileAtomically, AMissingFolderIsOneClearError) {
  const fs::path dir = Folder();
  const std::string path = (dir / "no" / "out.txt").string();
  EXPECT_THAT([&] { WriteFileAtomically(path, std::string("x")); },
              ThrowsMessage<InputError>(path + ": cannot write (No such file or directory)"));
}

TEST(WriteFileAtomically, RenameOntoAFolderFailsAndRemovesTheTemporary) {
  const fs::path dir = Folder();
  fs::create_directories(dir / "taken" / "inside");
  const std::string path = (dir / "taken").string();
  EXPECT_THAT([&] { WriteFileAtomically(path, std::string("x")); },
              ThrowsMessage<InputError>(
                  StartsWith(path + ": cannot rename the temporary file into place (")));
  EXPECT_EQ(Names(dir), std::vector<std::string>{"taken"});
}

TEST(ReplaceFileAtomically, TheWriterGetsATemporaryInTheSameFolder) {
  const fs::path dir = Folder();
  const std::string path = (dir / "cloud.pcd").string();
  std::string seen;
  ReplaceFileAtomically(path, [&](const std::string& temporary) {
    seen = temporary;
    std::ofstream(temporary) << "data";
  });
  EXPECT_EQ(fs::path(seen).parent_path(), dir);
  EXPECT_THAT(seen, StartsWith(path + ".tmp."));
  EXPECT_EQ(Slurp(path), "data");
  EXPECT_THAT(
      [&] {
        ReplaceFileAtomically(path, [&](const std::string& temporary) {
          std::ofstream(temporary) << "partial";
          throw InputError(path + ": cannot write the point cloud");
        });
      },
      ThrowsMessage<InputError>(HasSubstr("cannot write the point cloud")));
  EXPECT_EQ(Slurp(path), "data");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"cloud.pcd"});
}

}  // namespace
}  // namespace trigrasp
