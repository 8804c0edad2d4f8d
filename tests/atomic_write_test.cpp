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

TEST(WriteFileAtomically, AFolderOrALinkToOneIsRefusedBeforeAnythingIsWritten) {
  const fs::path dir = Folder();
  fs::create_directories(dir / "taken" / "inside");
  fs::create_directory_symlink("taken", dir / "link");
  const std::string path = (dir / "taken").string(), link = (dir / "link").string();
  EXPECT_THAT([&] { WriteFileAtomically(path, std::string("x")); },
              ThrowsMessage<InputError>(path + ": is a directory"));
  EXPECT_THAT([&] { WriteFileAtomically(link, std::string("x")); },
              ThrowsMessage<InputError>(link + ": links to a directory"));
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"link", "taken"}));
}

TEST(WriteFileAtomically, WritesThroughChainsOfLinksAndStopsAtALoop) {
  const fs::path dir = Folder();
  fs::create_symlink("b", dir / "a");
  fs::create_symlink("c.txt", dir / "b");
  WriteFileAtomically((dir / "a").string(), std::string("through"));
  EXPECT_TRUE(fs::is_symlink(dir / "a"));
  EXPECT_TRUE(fs::is_symlink(dir / "b"));
  std::ifstream in(dir / "c.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "through");
  fs::create_symlink("loop2", dir / "loop1");
  fs::create_symlink("loop1", dir / "loop2");
  const std::string loop = (dir / "loop1").string();
  EXPECT_THAT([&] { WriteFileAtomically(loop, std::string("x")); },
              ThrowsMessage<InputError>(loop + ": too many levels of symbolic links"));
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
