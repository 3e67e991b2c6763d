// PartialFile: temporary names beside the final path, the rename, and the clean-up of
// what was not committed.
#include "common/partial_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace dpw {
namespace {

namespace fs = std::filesystem;

class PartialFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/dpw_partial_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  static void Write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
  }
  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  std::string dir_;
};

TEST_F(PartialFileTest, TemporaryNamesSitBesideThePathWithTheExtensionKeptWhenAsked) {
  const std::string pid = std::to_string(getpid());
  EXPECT_EQ(PartialFile("/a.b/out.csv").temp(), "/a.b/out.csv.partial-" + pid);
  EXPECT_EQ(PartialFile("/a.b/out.avi", true).temp(), "/a.b/out.partial-" + pid + ".avi");
  EXPECT_EQ(PartialFile("/a.b/out", true).temp(), "/a.b/out.partial-" + pid);
  EXPECT_EQ(PartialFile("/a.b/.hidden", true).temp(), "/a.b/.hidden.partial-" + pid);
  EXPECT_EQ(PartialFile("fig.png", true).temp(), "fig.partial-" + pid + ".png");
  EXPECT_EQ(PartialFile("/a.b/fig.png", true).temp_name(), "fig.partial-" + pid + ".png");
}

TEST_F(PartialFileTest, CommitReplacesTheFinalFileAtOnce) {
  const std::string path = dir_ + "/out.csv";
  Write(path, "old");
  PartialFile part(path);
  Write(part.temp(), "new");
  EXPECT_EQ(Read(path), "old");  // untouched until the commit
  ASSERT_TRUE(part.Commit().ok());
  EXPECT_EQ(Read(path), "new");
  EXPECT_FALSE(fs::exists(part.temp()));
}

TEST_F(PartialFileTest, AnUncommittedFileIsRemovedAndTheFinalOneKept) {
  const std::string path = dir_ + "/out.csv";
  Write(path, "old");
  std::string temp;
  {
    PartialFile part(path);
    temp = part.temp();
    Write(temp, "half");
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_EQ(Read(path), "old");
}

TEST_F(PartialFileTest, AFailedRenameSaysWhyAndLeavesNothing) {
  const std::string path = dir_ + "/no/such/folder/out.csv";
  PartialFile part(dir_ + "/out.csv");
  Write(part.temp(), "data");
  PartialFile elsewhere(path);
  Write(elsewhere.temp(), "data");  // cannot be created: its folder is missing
  Status s = elsewhere.Commit();
  EXPECT_EQ(s.code(), Status::Code::kIoError);
  EXPECT_NE(s.message().find("cannot rename"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
  ASSERT_TRUE(part.Commit().ok());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace dpw
