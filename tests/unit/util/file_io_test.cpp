// Files in and out (src/util/file_io.cpp): reading in pieces with the bounded reader's
// checks, output paths checked before any work, and lock files only one process holds.
#include "hrimpact/util/file_io.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <string>

#include "hrimpact/core/error.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;

std::string Refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(InputFile, ReadsARegularFileInPiecesAndRefusesTheRest) {
  const fs::path dir = testing::TempDir("input_file");
  const std::string text(100000, 'x');
  testing::WriteText(dir / "f", text);
  InputFile f((dir / "f").string(), "a part");
  std::string got;
  char buf[4096];
  for (std::size_t n; (n = f.Read(buf, sizeof buf)) > 0;) got.append(buf, n);
  EXPECT_EQ(got, text);
  // A FIFO without a writer is refused by what it is (opening it would wait forever).
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  const std::string fifo = (dir / "fifo").string();
  EXPECT_EQ(Refusal([&] { InputFile g(fifo, "a part"); }),
            fifo + ": is a FIFO, not a regular file (expected a part)");
  EXPECT_NE(Refusal([&] { InputFile g("/dev/zero", "a part"); }).find("a character device"),
            std::string::npos);
  EXPECT_NE(Refusal([&] { InputFile g(dir.string(), "a part"); }).find("is a folder"),
            std::string::npos);
  EXPECT_NE(Refusal([&] { InputFile g((dir / "none").string(), "a part"); }).find("no such file"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(CheckOutputPath, RefusesWhatCouldNotBeWrittenBeforeAnyWork) {
  const fs::path dir = testing::TempDir("output_path");
  const std::string long_name = (dir / std::string(256, 'n')).string();
  EXPECT_NE(Refusal([&] {
              CheckOutputPath(long_name, "--output");
            }).find("the file name is 256 bytes long, the file system allows 255"),
            std::string::npos);
  const std::string long_path = dir.string() + std::string(5000, '/') + "f.csv";
  EXPECT_NE(Refusal([&] { CheckOutputPath(long_path, "--output"); }).find("the path is"),
            std::string::npos);
  EXPECT_EQ(Refusal([&] { AtomicFile a(long_name); }).rfind(long_name.substr(0, 100), 0), 0u);
  EXPECT_NE(Refusal([&] {
              CheckOutputPath("/dev/null", "--output");
            }).find("--output /dev/null: is a character device"),
            std::string::npos);
  EXPECT_NE(Refusal([&] {
              CheckOutputPath((dir / "no" / "f").string(), "--output");
            }).find("does not exist"),
            std::string::npos);
  EXPECT_NE(Refusal([&] { OutputFolder o(long_name, "--out"); }).find("--out "), std::string::npos);
  EXPECT_EQ(Refusal([&] { CheckOutputPath((dir / std::string(255, 'n')).string(), "--output"); }),
            "accepted");
  EXPECT_EQ(Refusal([&] { CheckOutputPath("-", "--output"); }), "accepted");
  EXPECT_EQ(fs::directory_iterator(dir), fs::directory_iterator());  // nothing written
  fs::remove_all(dir);
}

TEST(LockFile, OnlyOneHolderUntilReleased) {
  const fs::path dir = testing::TempDir("lock_file");
  const std::string path = (dir / ".lock").string();
  {
    LockFile first(path);
    EXPECT_TRUE(first.held());
    LockFile second(path);
    EXPECT_FALSE(second.held());
    EXPECT_TRUE(fs::exists(path));
  }
  EXPECT_FALSE(fs::exists(path));
  LockFile again(path);
  EXPECT_TRUE(again.held());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hrimpact
