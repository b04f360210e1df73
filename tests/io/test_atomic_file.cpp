#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "formation/io/atomic_file.hpp"
#include "support/files.hpp"
#include "support/thrown.hpp"

namespace formation::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return ::formation::testing::fresh_dir("atomic_" + name); }
using ::formation::testing::read_file;
using ::formation::testing::thrown;

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, CommitPutsTheWholeFileInPlaceAndLeavesNoTemporary) {
  const fs::path dir = fresh_dir("commit");
  const fs::path path = dir / "final.png";
  {
    std::ofstream(path) << "the earlier run's";
    AtomicFile file(path);
    EXPECT_EQ(file.temp_path().parent_path(), dir);
    EXPECT_TRUE(file.temp_path().filename().string().starts_with(".tmp-"));
    EXPECT_TRUE(file.temp_path().filename().string().ends_with("-final.png")) << "keeps the extension";
    file.write("new ");
    file.write("bytes");
    // Until commit the earlier file is untouched.
    EXPECT_EQ(read_file(path), "the earlier run's");
    file.commit();
  }
  EXPECT_EQ(read_file(path), "new bytes");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, DroppedUncommittedItLeavesNothing) {
  const fs::path dir = fresh_dir("dropped");
  {
    AtomicFile file(dir / "metrics.json");
    file.write("{\"half\":");
    EXPECT_TRUE(fs::exists(file.temp_path()));
  }
  EXPECT_EQ(entries(dir), 0u);
  {
    AtomicFile file(dir / "trajectory.csv", dir / "trajectory.csv.partial");
    file.write("t,robot,x,y,theta,v,omega\n");
    EXPECT_EQ(read_file(dir / "trajectory.csv.partial"), "t,robot,x,y,theta,v,omega\n");
  }
  EXPECT_EQ(entries(dir), 0u);
}

// /dev/full takes no byte: every write fails with ENOSPC, as on a full disk.
// The temporary is a symbolic link to it; dropping the file removes the
// link, never /dev/full.
TEST(AtomicFile, AFullDiskIsAnErrorNamingThePathAndNothingIsPutInPlace) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const fs::path dir = fresh_dir("full");
  const fs::path path = dir / "metrics.json";
  const fs::path temp = dir / "metrics.json.partial";
  fs::create_symlink("/dev/full", temp);
  {
    AtomicFile file(path, temp);
    const std::string err = thrown<FileError>([&] { file.write(std::string(100000, 'x')); });
    EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
    EXPECT_NE(err.find(path.string()), std::string::npos) << err;
    // The first failure stays: a later write or the commit says it again.
    EXPECT_EQ(thrown<FileError>([&] { file.write("more"); }), err);
    EXPECT_EQ(thrown<FileError>([&] { file.commit(); }), err);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(fs::symlink_status(temp)));
  EXPECT_TRUE(fs::exists("/dev/full"));
}

// The write a C library's callback makes (cairo, giflib) must not throw: it
// says false and keeps the reason for check(), which throws it.
TEST(AtomicFile, AFailedCallbackWriteIsKeptForCheck) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  const fs::path dir = fresh_dir("callback");
  const fs::path temp = dir / "final.png.partial";
  fs::create_symlink("/dev/full", temp);
  AtomicFile file(dir / "final.png", temp);
  EXPECT_NO_THROW(file.check());
  EXPECT_FALSE(file.write_or_keep_failure(std::string(100000, 'x')));
  EXPECT_NE(thrown<FileError>([&] { file.check(); }).find("No space left on device"), std::string::npos);
}

TEST(AtomicFile, AMissingDirectoryIsAnErrorNamingThePath) {
  const fs::path path = fs::path(::testing::TempDir()) / "formation_no_such_dir" / "final.svg";
  const std::string err = thrown<FileError>([&] { write_file_atomically(path, "<svg/>"); });
  EXPECT_NE(err.find(path.string()), std::string::npos) << err;
  EXPECT_NE(err.find("No such file or directory"), std::string::npos) << err;
}

TEST(AtomicFile, WriteFileAtomicallyReplacesAFileAndNotASymlinksTarget) {
  const fs::path dir = fresh_dir("replace");
  std::ofstream(dir / "target") << "kept";
  fs::create_symlink(dir / "target", dir / "scenario.yaml");
  write_file_atomically(dir / "scenario.yaml", "name: x\n");
  EXPECT_EQ(read_file(dir / "scenario.yaml"), "name: x\n");
  EXPECT_FALSE(fs::is_symlink(dir / "scenario.yaml"));
  EXPECT_EQ(read_file(dir / "target"), "kept");
}

}  // namespace
}  // namespace formation::io
