#include "output_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/stat.h>

#include "run_herd.hpp"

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

TEST(OutputFile, ANonRegularFileIsNeverReplaced) {
  // `herd horse --out /dev/full` (as root) used to replace the device by a regular file.
  const std::filesystem::path folder = std::filesystem::path(testing::TempDir()) / "herd_output_fifo";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder / "a_folder");
  const std::filesystem::path fifo = folder / "fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const auto& path : {fifo, folder / "a_folder"}) {
    const Status written = write_text_file(path, "x");
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error().message, path.string() + ": exists and is not a regular file; not replaced");
  }
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_TRUE(std::filesystem::is_directory(folder / "a_folder"));
  // Nor one at the partial name beside it.
  ASSERT_EQ(mkfifo((folder / "out.txt.partial").c_str(), 0600), 0);
  EXPECT_FALSE(write_text_file(folder / "out.txt", "x"));
  EXPECT_FALSE(std::filesystem::exists(folder / "out.txt"));
  std::filesystem::remove_all(folder);
}

TEST(OutputFile, HorseRefusesANonRegularOut) {
  const std::filesystem::path folder = std::filesystem::path(testing::TempDir()) / "herd_horse_fifo";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const std::filesystem::path fifo = folder / "horse.glb";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const auto outcome = cli::test_support::run_herd({"horse", "--out", fifo.string()});
  EXPECT_EQ(outcome.status, 1);
  EXPECT_EQ(outcome.err,
            "herd horse: " + fifo.string() + ": exists and is not a regular file; not replaced\n");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace herd::scenes
