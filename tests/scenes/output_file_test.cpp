#include "output_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace herd::scenes {
namespace {

TEST(OutputFile, WriteTextFileReplacesWholeFiles) {
  const std::filesystem::path folder = std::filesystem::path(testing::TempDir()) / "herd_output_file";
  std::filesystem::create_directories(folder);
  const std::filesystem::path file = folder / "out.txt";
  ASSERT_TRUE(write_text_file(file, "first\n"));
  ASSERT_TRUE(write_text_file(file, "second\n"));
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second\n");
  EXPECT_FALSE(std::filesystem::exists(folder / "out.txt.partial"));
  const Status missing = write_text_file(folder / "no_such_folder" / "x.txt", "x");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no_such_folder"), std::string::npos);
}

}  // namespace
}  // namespace herd::scenes
