// StagingFolder (plots/src/staging.cpp): a folder built out of sight and published in one
// step; the previous output survives a failure; user files and symlinks are never destroyed.
#include "shipstab/plots/staging.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "plots/image_check.h"
#include "shipstab/types.h"

namespace fs = std::filesystem;
using shipstab::plots::StagingFolder;
using shipstab::test::read_all;

namespace {

fs::path fresh_base(const std::string& name) {
  return shipstab::test::fresh_test_dir("staging", name);
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Entries of `dir` whose name starts with '.' (staging or backup folders left behind).
int hidden_entries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string()[0] == '.';
  return n;
}

const auto kAnyName = [](const std::string&) { return true; };

}  // namespace

TEST(StagingFolder, NewDestinationIsCreatedOnPublish) {
  const fs::path base = fresh_base("new");
  const fs::path dest = base / "a" / "report";
  {
    StagingFolder s(dest);
    EXPECT_EQ(s.path().parent_path(), dest.parent_path());
    EXPECT_FALSE(fs::exists(dest));
    write(s.path() / "index.html", "new");
    s.publish(kAnyName);
  }
  EXPECT_EQ(read_all(dest / "index.html"), "new");
  EXPECT_EQ(hidden_entries(base / "a"), 0);
  fs::remove_all(base);
}

TEST(StagingFolder, PreviousOutputIsReplacedAsAWhole) {
  const fs::path base = fresh_base("swap");
  const fs::path dest = base / "report";
  fs::create_directories(dest);
  write(dest / "index.html", "old");
  write(dest / "stale.png", "old figure");
  {
    StagingFolder s(dest);
    write(s.path() / "index.html", "new");
    s.publish([](const std::string& name) { return name == "index.html" || name == "stale.png"; });
  }
  EXPECT_EQ(read_all(dest / "index.html"), "new");
  EXPECT_FALSE(fs::exists(dest / "stale.png"));
  EXPECT_EQ(hidden_entries(base), 0);
  fs::remove_all(base);
}

TEST(StagingFolder, UserFilesAreKept) {
  // A file the output does not own (or a sub-folder): the new files are moved in one by one.
  const fs::path base = fresh_base("merge");
  const fs::path dest = base / "report";
  fs::create_directories(dest / "sub");
  write(dest / "index.html", "old");
  write(dest / "my notes.txt", "mine");
  {
    StagingFolder s(dest);
    write(s.path() / "index.html", "new");
    write(s.path() / "report.json", "{}");
    s.publish([](const std::string& name) { return name == "index.html"; });
  }
  EXPECT_EQ(read_all(dest / "index.html"), "new");
  EXPECT_EQ(read_all(dest / "report.json"), "{}");
  EXPECT_EQ(read_all(dest / "my notes.txt"), "mine");
  EXPECT_TRUE(fs::is_directory(dest / "sub"));
  EXPECT_EQ(hidden_entries(base), 0);
  EXPECT_EQ(hidden_entries(dest), 0);
  fs::remove_all(base);
}

TEST(StagingFolder, SymlinkedDestinationIsKeptAndItsTargetUpdated) {
  const fs::path base = fresh_base("link");
  const fs::path target = base / "real";
  fs::create_directories(target);
  write(target / "index.html", "old");
  fs::create_directory_symlink(target, base / "report");
  {
    StagingFolder s(base / "report");
    write(s.path() / "index.html", "new");
    s.publish(kAnyName);
  }
  EXPECT_TRUE(fs::is_symlink(base / "report"));
  EXPECT_EQ(read_all(target / "index.html"), "new");
  EXPECT_EQ(hidden_entries(base), 0);
  EXPECT_EQ(hidden_entries(target), 0);
  fs::remove_all(base);  // removes the link, not through it
}

TEST(StagingFolder, NothingChangesWithoutPublish) {
  // A run that fails (throws) before publish: the previous output stays byte for byte, and the
  // staging folder is gone.
  const fs::path base = fresh_base("fail");
  const fs::path dest = base / "report";
  fs::create_directories(dest);
  write(dest / "simulation.csv", "old");
  try {
    StagingFolder s(dest);
    write(s.path() / "simulation.csv", "new");
    throw std::runtime_error("an analysis failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read_all(dest / "simulation.csv"), "old");
  EXPECT_EQ(hidden_entries(base), 0);
  fs::remove_all(base);
}

TEST(StagingFolder, FileInTheWayIsAnError) {
  const fs::path base = fresh_base("file");
  write(base / "report", "x");
  EXPECT_THROW(StagingFolder(base / "report"), shipstab::InvalidInput);
  EXPECT_EQ(read_all(base / "report"), "x");
  fs::remove_all(base);
}
