// The one input reader: regular files and pipes up to a bound; folders, devices, missing files and
// anything larger refused with the file's name and role.
#include "ebug/tools/input_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "tool_test.h"

namespace ebug::tools {
namespace {

namespace fs = std::filesystem;

// The message of the InputError that reading `path` throws, or "" if it throws none.
std::string error_of(const fs::path& path, size_t max_bytes) {
  try {
    read_input_file(path, "test input", max_bytes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

using InputFileTest = ebug::testing::ScratchDirTest;

TEST_F(InputFileTest, AFileIsReadWhole) {
  const std::string text = std::string("a\0b\n", 4) + std::string(100000, 'x');
  EXPECT_EQ(read_input_file(write("in.txt", text), "test input", text.size()), text);
  EXPECT_EQ(read_input_file(write("empty.txt", ""), "test input", 10), "");
}

TEST_F(InputFileTest, AMissingFileAFolderAndADeviceAreRefusedByName) {
  EXPECT_EQ(error_of(dir() / "missing.txt", 10),
            (dir() / "missing.txt").string() + ": cannot read test input: No such file or directory");
  EXPECT_EQ(error_of(dir(), 10), dir().string() + ": cannot read test input: it is a folder");
  // /dev/zero never ends: read, it would grow the tool until the kernel kills it.
  EXPECT_EQ(error_of("/dev/zero", 10), "/dev/zero: cannot read test input: not a file or a pipe (a device)");
}

TEST_F(InputFileTest, AFileLargerThanTheBoundIsRefused) {
  const fs::path path = write("big.txt", std::string(11, 'x'));
  EXPECT_EQ(error_of(path, 10),
            path.string() + ": cannot read test input: larger than 10 bytes, not a test input");
  EXPECT_EQ(read_input_file(path, "test input", 11).size(), 11u);
  EXPECT_NE(error_of(path, 0).find("larger than 0 bytes"), std::string::npos);
}

TEST_F(InputFileTest, APipeIsReadUpToTheBound) {
  for (const size_t bytes : {size_t{10}, size_t{11}}) {
    int ends[2] = {-1, -1};
    ASSERT_EQ(::pipe(ends), 0);
    const std::string text(bytes, 'p');
    ASSERT_EQ(::write(ends[1], text.data(), text.size()), static_cast<ssize_t>(text.size()));
    ::close(ends[1]);  // the writer is done: the reader sees the end after the bytes
    const fs::path path = "/proc/self/fd/" + std::to_string(ends[0]);
    if (bytes == 10) {
      EXPECT_EQ(read_input_file(path, "test input", 10), text);
    } else {
      EXPECT_NE(error_of(path, 10).find(": cannot read test input: larger than 10 bytes"), std::string::npos);
    }
    ::close(ends[0]);
  }
}

TEST_F(InputFileTest, TheBoundIsSaidInMiBWhenItIsLarge) {
  const fs::path path = write("big.txt", std::string((size_t{1} << 20) + 1, 'x'));
  EXPECT_NE(error_of(path, size_t{1} << 20).find("larger than 1 MiB, not a test input"), std::string::npos);
}

}  // namespace
}  // namespace ebug::tools
