#include "frame_image.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace herd::scenes {

std::uint64_t frame_hash(const anim::Image& image) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  const auto mix = [&hash](std::uint8_t byte) {
    hash ^= byte;
    hash *= 0x100000001b3ull;
  };
  for (const int value : {image.width, image.height, image.channels}) {
    for (int shift = 0; shift < 32; shift += 8)
      mix(static_cast<std::uint8_t>(static_cast<unsigned>(value) >> shift));
  }
  for (const std::uint8_t byte : image.pixels) mix(byte);
  return hash;
}

}  // namespace herd::scenes
