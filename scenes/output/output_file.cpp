#include "output_file.hpp"

#include <fstream>
#include <string>
#include <system_error>

namespace herd::scenes {

Status check_output_file(const std::filesystem::path& file) {
  std::error_code error;
  // symlink_status: a link is not followed to whatever it names (a device, say); it is replaced.
  const auto status = std::filesystem::symlink_status(file, error);
  if (status.type() == std::filesystem::file_type::not_found) return Ok{};
  if (error) return Error{file.string() + ": cannot write: " + error.message()};
  if (status.type() != std::filesystem::file_type::regular &&
      status.type() != std::filesystem::file_type::symlink) {
    return Error{file.string() + ": exists and is not a regular file; not replaced"};
  }
  return Ok{};
}

Status write_file(const std::filesystem::path& file, std::span<const std::uint8_t> bytes) {
  std::filesystem::path partial = file;
  partial += ".partial";
  if (Status ok = check_output_file(file); !ok) return ok;
  if (Status ok = check_output_file(partial); !ok) return ok;
  {
    std::ofstream stream(partial, std::ios::binary | std::ios::trunc);
    if (stream)
      stream.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (stream) stream.close();
    if (!stream) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      return Error{file.string() + ": cannot write"};
    }
  }
  std::error_code renamed;
  std::filesystem::rename(partial, file, renamed);
  if (renamed) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    return Error{file.string() + ": cannot write: " + renamed.message()};
  }
  return Ok{};
}

Status write_text_file(const std::filesystem::path& file, std::string_view text) {
  return write_file(file, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

}  // namespace herd::scenes
