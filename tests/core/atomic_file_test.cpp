#include "teleassist/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include "teleassist/core/error.hpp"
#include "testing.hpp"

namespace teleassist::core {
namespace {

TEST(AtomicFileTest, TargetAppearsOnlyOnCommit) {
  const std::filesystem::path dir = testing::MakeTempDir("atomic");
  const std::filesystem::path target = dir / "out.csv";
  {
    AtomicFile out(target);
    out.stream() << "a,b\n1,2\n";
    EXPECT_FALSE(std::filesystem::exists(target));
    EXPECT_TRUE(std::filesystem::exists(out.temporary()));
    out.Commit();
  }
  EXPECT_EQ(ReadFile(target), "a,b\n1,2\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
}

TEST(AtomicFileTest, AbandonedWriteLeavesNothing) {
  const std::filesystem::path dir = testing::MakeTempDir("atomic");
  const std::filesystem::path target = dir / "out.csv";
  {
    AtomicFile out(target);
    out.stream() << "partial";
  }
  EXPECT_FALSE(std::filesystem::exists(target));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 0);
}

TEST(AtomicFileTest, MissingFolderIsAnIoError) {
  try {
    AtomicFile out("/nonexistent_teleassist_dir/x.csv");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.code(), ExitCode::kIoError);
    EXPECT_NE(std::string(e.what()).find("/nonexistent_teleassist_dir/x.csv"), std::string::npos);
  }
}

TEST(ReadFileTest, MissingFileNamesThePath) {
  try {
    ReadFile("/nonexistent_teleassist.txt");
    FAIL() << "expected MissingInputError";
  } catch (const MissingInputError& e) {
    EXPECT_EQ(e.code(), ExitCode::kNoInput);
    EXPECT_STREQ(e.what(), "/nonexistent_teleassist.txt: no such file");
  }
}

}  // namespace
}  // namespace teleassist::core
