#include "coat_memory.hpp"

#include <algorithm>
#include <cstdio>

namespace herd::scenes {

std::string describe_bytes(std::uint64_t bytes) {
  const double mib = static_cast<double>(bytes) / (1024.0 * 1024.0);
  char text[32];
  std::snprintf(text, sizeof text, "%.0f MiB", mib);
  return text;
}

Result<int> coat_texture_size(int requested, int base_width, int layers, std::uint64_t memory,
                              render::CoatFormat format) {
  const auto array_bytes = [&](int size) {
    return static_cast<std::uint64_t>(layers) * render::coat_bytes(size, format);
  };
  int size = requested;
  if (size == 0) {
    size = auto_texture_size;
    while (size > base_width && size > min_auto_texture_size) size /= 2;
    while (size > min_auto_texture_size && array_bytes(size) > memory) size /= 2;
  }
  if (array_bytes(size) > memory) {
    return Error{"texture size " + std::to_string(size) + ": " + std::to_string(layers) + " " +
                 std::string(render::to_string(format)) + " layers need " +
                 describe_bytes(array_bytes(size)) + ", more than the " + describe_bytes(memory) +
                 " texture memory allowed (choose a smaller texture size)"};
  }
  return size;
}

}  // namespace herd::scenes
