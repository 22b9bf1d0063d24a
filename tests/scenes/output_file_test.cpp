#include "output_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <utility>

#include <sys/stat.h>

#include "output_folder.hpp"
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

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A fresh, empty folder under the test's temporary directory.
std::filesystem::path fresh_folder(const char* name) {
  const std::filesystem::path folder = std::filesystem::path(testing::TempDir()) / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

TEST(OutputFolder, ANewFolderAppearsOnlyOnCommit) {
  const std::filesystem::path root = fresh_folder("herd_output_folder_new");
  const std::filesystem::path dir = root / "run";
  Result<OutputFolder> folder = OutputFolder::open(dir);
  ASSERT_TRUE(folder) << folder.error().message;
  EXPECT_EQ(folder->path(), root / "run.partial");
  EXPECT_EQ(folder->destination(), dir);
  ASSERT_TRUE(write_text_file(folder->path() / "a.txt", "a\n"));
  EXPECT_FALSE(std::filesystem::exists(dir));
  ASSERT_TRUE(folder->commit());
  EXPECT_EQ(read_text(dir / "a.txt"), "a\n");
  EXPECT_FALSE(std::filesystem::exists(root / "run.partial"));
  EXPECT_FALSE(folder->commit());  // once only
  // A trailing separator names the same folder: its partial twin is beside it, not inside.
  Result<OutputFolder> slashed = OutputFolder::open(root.string() + "/other/");
  ASSERT_TRUE(slashed) << slashed.error().message;
  EXPECT_EQ(slashed->path(), root / "other.partial");
  EXPECT_FALSE(std::filesystem::exists(root / "other"));
  std::filesystem::remove_all(root);
}

TEST(OutputFolder, AnExistingFolderKeepsItsOtherFiles) {
  const std::filesystem::path root = fresh_folder("herd_output_folder_existing");
  const std::filesystem::path dir = root / "run";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(write_text_file(dir / "kept.txt", "kept\n"));
  ASSERT_TRUE(write_text_file(dir / "a.txt", "old\n"));
  Result<OutputFolder> folder = OutputFolder::open(dir);
  ASSERT_TRUE(folder) << folder.error().message;
  ASSERT_TRUE(write_text_file(folder->path() / "a.txt", "new\n"));
  EXPECT_EQ(read_text(dir / "a.txt"), "old\n");  // nothing moves before commit()
  ASSERT_TRUE(folder->commit());
  EXPECT_EQ(read_text(dir / "a.txt"), "new\n");
  EXPECT_EQ(read_text(dir / "kept.txt"), "kept\n");
  EXPECT_FALSE(std::filesystem::exists(root / "run.partial"));
  std::filesystem::remove_all(root);
}

TEST(OutputFolder, AClashMovesNothing) {
  // A folder in DIR where a file of the run would go: nothing of the run lands, DIR is untouched.
  const std::filesystem::path root = fresh_folder("herd_output_folder_clash");
  const std::filesystem::path dir = root / "run";
  std::filesystem::create_directories(dir / "b.txt");
  Result<OutputFolder> folder = OutputFolder::open(dir);
  ASSERT_TRUE(folder) << folder.error().message;
  ASSERT_TRUE(write_text_file(folder->path() / "a.txt", "a\n"));
  ASSERT_TRUE(write_text_file(folder->path() / "b.txt", "b\n"));
  const Status committed = folder->commit();
  ASSERT_FALSE(committed);
  EXPECT_EQ(committed.error().message,
            (dir / "b.txt").string() + ": exists and is not a regular file; not replaced");
  EXPECT_FALSE(std::filesystem::exists(dir / "a.txt"));
  EXPECT_TRUE(std::filesystem::is_directory(dir / "b.txt"));
  EXPECT_FALSE(std::filesystem::exists(root / "run.partial"));
  std::filesystem::remove_all(root);
}

TEST(OutputFolder, WithoutCommitNothingIsLeft) {
  const std::filesystem::path root = fresh_folder("herd_output_folder_dropped");
  const std::filesystem::path dir = root / "run";
  {
    Result<OutputFolder> folder = OutputFolder::open(dir);
    ASSERT_TRUE(folder) << folder.error().message;
    ASSERT_TRUE(write_text_file(folder->path() / "a.txt", "a\n"));
    // Moved from, the first owner forgets the folder; the second removes it.
    std::optional<OutputFolder> moved(std::move(*folder));
    EXPECT_TRUE(std::filesystem::exists(root / "run.partial" / "a.txt"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_FALSE(std::filesystem::exists(root / "run.partial"));
  std::filesystem::remove_all(root);
}

TEST(OutputFolder, RefusesWhatIsNotAFolderAndClearsWhatAKilledRunLeft) {
  const std::filesystem::path root = fresh_folder("herd_output_folder_refused");
  ASSERT_TRUE(write_text_file(root / "file", "x"));
  const std::filesystem::path fifo = root / "fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const auto& path : {root / "file", fifo}) {
    Result<OutputFolder> folder = OutputFolder::open(path);
    ASSERT_FALSE(folder);
    EXPECT_EQ(folder.error().message, path.string() + ": exists and is not a folder");
  }
  EXPECT_FALSE(std::filesystem::exists(root / "file.partial"));
  // A partial folder from a run killed outright is emptied; a file at that name is refused.
  std::filesystem::create_directories(root / "run.partial");
  ASSERT_TRUE(write_text_file(root / "run.partial" / "stale.txt", "x"));
  Result<OutputFolder> folder = OutputFolder::open(root / "run");
  ASSERT_TRUE(folder) << folder.error().message;
  EXPECT_TRUE(std::filesystem::is_empty(folder->path()));
  ASSERT_TRUE(write_text_file(root / "other.partial", "x"));
  Result<OutputFolder> refused = OutputFolder::open(root / "other");
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, (root / "other.partial").string() + ": exists and is not a folder");
  EXPECT_EQ(read_text(root / "other.partial"), "x");
  std::filesystem::remove_all(root);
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
