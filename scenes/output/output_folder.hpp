#pragma once
// A command's output folder that appears only once complete. The files go into DIR.partial
// beside DIR; commit() moves them into DIR (renaming the whole folder when DIR is new, file by
// file into an existing DIR, whose other files stay). A run that fails, is stopped or throws
// leaves DIR as it was: the destructor removes DIR.partial unless commit() succeeded. A folder
// left by a run killed outright (SIGKILL, power) is removed by the next run's open().

#include <filesystem>

#include "herd/anim/result.hpp"

namespace herd::scenes {

class OutputFolder {
 public:
  /// Checks `dir` (absent, or a folder: a file, device or FIFO there is an Error "DIR: exists and
  /// is not a folder") and makes DIR.partial empty (beside DIR, also when `dir` ends in a
  /// separator). Errors name the folder and the reason.
  [[nodiscard]] static Result<OutputFolder> open(const std::filesystem::path& dir);

  OutputFolder(OutputFolder&& other) noexcept;
  OutputFolder& operator=(OutputFolder&& other) noexcept;
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder();

  /// Where the files go until commit(): DIR.partial.
  [[nodiscard]] const std::filesystem::path& path() const { return partial_; }
  /// The folder the files end in: DIR.
  [[nodiscard]] const std::filesystem::path& destination() const { return destination_; }

  /// Moves everything into DIR. Into an existing DIR every name is checked first
  /// (check_output_file: a folder, device or FIFO of the same name is an Error and nothing
  /// moves). After an Error DIR.partial is removed as well.
  [[nodiscard]] Status commit();

  /// Removes DIR.partial now (the destructor does it too).
  void discard();

 private:
  OutputFolder(std::filesystem::path destination, std::filesystem::path partial);

  std::filesystem::path destination_;
  std::filesystem::path partial_;  ///< empty once committed or discarded
};

}  // namespace herd::scenes
