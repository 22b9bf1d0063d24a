#include "herd/anim/file_bytes.hpp"

#include <fstream>
#include <string>
#include <system_error>

#include "herd/anim/limits.hpp"

namespace herd::anim {

Result<std::vector<std::uint8_t>> read_file_bytes(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) return Error{file + ": cannot open (" + error.message() + ")"};
  if (size > limits::max_file_bytes) {
    return Error{file + ": " + std::to_string(size) + " bytes exceeds the limit of " +
                 std::to_string(limits::max_file_bytes / limits::mib) + " MiB"};
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    return Error{file + ": cannot read"};
  }
  return bytes;
}

}  // namespace herd::anim
