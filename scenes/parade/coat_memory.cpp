#include "coat_memory.hpp"

#include <algorithm>
#include <cstdio>

namespace herd::scenes {

std::uint64_t mipmapped_rgba8_bytes(int size) {
  std::uint64_t bytes = 0;
  for (std::uint64_t edge = static_cast<std::uint64_t>(std::max(size, 1));;
       edge = std::max<std::uint64_t>(1, edge / 2)) {
    bytes += edge * edge * 4;
    if (edge == 1) break;
  }
  return bytes;
}

std::string describe_bytes(std::uint64_t bytes) {
  const double mib = static_cast<double>(bytes) / (1024.0 * 1024.0);
  char text[32];
  std::snprintf(text, sizeof text, "%.0f MiB", mib);
  return text;
}

Result<int> coat_texture_size(int requested, int base_width, int layers, std::uint64_t memory) {
  const auto array_bytes = [&](int size) {
    return static_cast<std::uint64_t>(layers) * mipmapped_rgba8_bytes(size);
  };
  int size = requested;
  if (size == 0) {
    size = auto_texture_size;
    while (size > base_width && size > min_auto_texture_size) size /= 2;
    while (size > min_auto_texture_size && array_bytes(size) > memory) size /= 2;
  }
  if (array_bytes(size) > memory) {
    return Error{"texture size " + std::to_string(size) + ": " + std::to_string(layers) + " layers need " +
                 describe_bytes(array_bytes(size)) + ", more than the " + describe_bytes(memory) +
                 " texture memory allowed (choose a smaller texture size)"};
  }
  return size;
}

}  // namespace herd::scenes
