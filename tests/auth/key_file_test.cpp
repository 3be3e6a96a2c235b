// The base station's key file: one AES-128 key as 32 hex digits, readable by its owner only.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "ebug/auth/nettle_cipher.h"

namespace ebug::auth {
namespace {

class KeyFile : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& text, mode_t mode = 0600) {
    const auto path = std::filesystem::path(::testing::TempDir()) /
                      ("ebug_key_" + std::to_string(counter_++) + "_" +
                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(path) << text;
    ::chmod(path.c_str(), mode);
    return path;
  }
  static std::string error_of(const std::filesystem::path& path) {
    try {
      read_key_file(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  int counter_ = 0;
};

TEST_F(KeyFile, ReadsTheKeyAmongCommentsAndBlankLines) {
  const Key key = read_key_file(write("# eBug network key\n\n2b7e151628aed2a6ABF7158809cf4f3c\n"));
  EXPECT_EQ(key[0], 0x2b);
  EXPECT_EQ(key[7], 0xa6);
  EXPECT_EQ(key[8], 0xab);
  EXPECT_EQ(key[15], 0x3c);
}

TEST_F(KeyFile, RefusesAFileOthersCanRead) {
  const auto path = write("2b7e151628aed2a6abf7158809cf4f3c\n", 0644);
  const std::string error = error_of(path);
  EXPECT_NE(error.find(path.string()), std::string::npos) << error;
  EXPECT_NE(error.find("mode 0644"), std::string::npos) << error;
  EXPECT_NE(error.find("chmod 600"), std::string::npos) << error;
  EXPECT_NE(error_of(write("2b7e151628aed2a6abf7158809cf4f3c\n", 0620)), "");
}

TEST_F(KeyFile, RefusesBadFormatsNamingTheLine) {
  EXPECT_NE(
      error_of(write("# c\n2b7e151628aed2a6abf7158809cf4f\n")).find("line 2: a key is 32 hexadecimal digits"),
      std::string::npos);
  EXPECT_NE(
      error_of(write("2b7e151628aed2a6abf7158809cf4fxx\n")).find("line 1: character 31 is not hexadecimal"),
      std::string::npos);
  EXPECT_NE(error_of(write("2b7e151628aed2a6abf7158809cf4f3c\n2b7e151628aed2a6abf7158809cf4f3c\n"))
                .find("line 2: a second key"),
            std::string::npos);
  EXPECT_NE(error_of(write("# nothing\n")).find("no key"), std::string::npos);
  EXPECT_NE(error_of(std::filesystem::path(::testing::TempDir()) / "no-such-key-file").find("No such file"),
            std::string::npos);
  EXPECT_NE(error_of(::testing::TempDir()).find("not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace ebug::auth
