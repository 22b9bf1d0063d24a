#include "output_file.hpp"

#include <fstream>
#include <string>
#include <system_error>

namespace herd::scenes {

Status write_file(const std::filesystem::path& file, std::span<const std::uint8_t> bytes) {
  std::filesystem::path partial = file;
  partial += ".partial";
  {
    std::ofstream stream(partial, std::ios::binary | std::ios::trunc);
    if (stream) stream.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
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
