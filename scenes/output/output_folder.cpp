#include "output_folder.hpp"

#include <string>
#include <system_error>
#include <utility>

#include "output_file.hpp"

namespace herd::scenes {

namespace fs = std::filesystem;

namespace {

std::string reason(const std::error_code& error) { return error ? " (" + error.message() + ")" : ""; }

}  // namespace

Result<OutputFolder> OutputFolder::open(const fs::path& given) {
  // "out/" names the folder "out": its partial twin is "out.partial", not "out/.partial".
  fs::path dir = given;
  while (dir.has_parent_path() && !dir.has_filename() && dir != dir.root_path()) dir = dir.parent_path();
  std::error_code error;
  // symlink_status: a link named DIR counts as what it is, a link, not as what it points to.
  const fs::file_status status = fs::symlink_status(dir, error);
  if (fs::exists(status) && !fs::is_directory(status)) {
    // A link to a folder is written through; anything else there is not ours to replace.
    if (!fs::is_symlink(status) || !fs::is_directory(dir, error))
      return Error{dir.string() + ": exists and is not a folder"};
  }
  fs::path partial = dir;
  partial += ".partial";
  const fs::file_status left = fs::symlink_status(partial, error);
  if (fs::exists(left)) {
    if (!fs::is_directory(left)) return Error{partial.string() + ": exists and is not a folder"};
    fs::remove_all(partial, error);  // left by a run that was killed outright
    if (error) return Error{partial.string() + ": cannot remove what an earlier run left" + reason(error)};
  }
  fs::create_directories(partial, error);
  if (error || !fs::is_directory(partial))
    return Error{dir.string() + ": cannot make the folder" + reason(error)};
  return OutputFolder(dir, std::move(partial));
}

OutputFolder::OutputFolder(fs::path destination, fs::path partial)
    : destination_(std::move(destination)), partial_(std::move(partial)) {}

OutputFolder::OutputFolder(OutputFolder&& other) noexcept
    : destination_(std::move(other.destination_)), partial_(std::exchange(other.partial_, {})) {}

OutputFolder& OutputFolder::operator=(OutputFolder&& other) noexcept {
  if (this != &other) {
    discard();
    destination_ = std::move(other.destination_);
    partial_ = std::exchange(other.partial_, {});
  }
  return *this;
}

OutputFolder::~OutputFolder() { discard(); }

void OutputFolder::discard() {
  if (partial_.empty()) return;
  std::error_code ignored;
  fs::remove_all(partial_, ignored);
  partial_.clear();
}

Status OutputFolder::commit() {
  if (partial_.empty()) return Error{destination_.string() + ": already written"};
  const auto fail = [this](const std::string& message) -> Status {
    discard();
    return Error{message};
  };
  std::error_code error;
  if (!fs::exists(destination_, error)) {
    fs::rename(partial_, destination_, error);
    if (error) return fail(destination_.string() + ": cannot write: " + error.message());
    partial_.clear();
    return Ok{};
  }
  // Every name is checked before the first moves, so a clash leaves DIR untouched.
  for (const fs::directory_entry& entry : fs::directory_iterator(partial_, error)) {
    if (Status ok = check_output_file(destination_ / entry.path().filename()); !ok)
      return fail(ok.error().message);
  }
  if (error) return fail(partial_.string() + ": cannot read: " + error.message());
  for (const fs::directory_entry& entry : fs::directory_iterator(partial_, error)) {
    fs::rename(entry.path(), destination_ / entry.path().filename(), error);
    if (error) return fail(destination_.string() + ": cannot write: " + error.message());
  }
  discard();
  return Ok{};
}

}  // namespace herd::scenes
