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

anim::Image resize_square(const anim::Image& image, int size) {
  anim::Image out{image.name, size, size, image.channels, {}};
  const int channels = image.channels;
  out.pixels.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size) *
                    static_cast<std::size_t>(channels));
  if (image.width <= 0 || image.height <= 0 || channels <= 0) return out;
  const auto texel = [&](int x, int y, int c) {
    x = std::clamp(x, 0, image.width - 1);
    y = std::clamp(y, 0, image.height - 1);
    return static_cast<double>(
        image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                      static_cast<std::size_t>(x)) *
                         static_cast<std::size_t>(channels) +
                     static_cast<std::size_t>(c)]);
  };
  const double sx = static_cast<double>(image.width) / size;
  const double sy = static_cast<double>(image.height) / size;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      for (int c = 0; c < channels; ++c) {
        double value = 0.0;
        if (sx >= 1.0 && sy >= 1.0) {
          // Shrinking: the mean of the source texels whose centres fall in this texel's footprint.
          const int x0 = static_cast<int>(std::floor(x * sx));
          const int x1 = std::max(x0 + 1, static_cast<int>(std::floor((x + 1) * sx)));
          const int y0 = static_cast<int>(std::floor(y * sy));
          const int y1 = std::max(y0 + 1, static_cast<int>(std::floor((y + 1) * sy)));
          double sum = 0.0;
          for (int v = y0; v < y1; ++v) {
            for (int u = x0; u < x1; ++u) sum += texel(u, v, c);
          }
          value = sum / static_cast<double>((x1 - x0) * (y1 - y0));
        } else {
          const double u = (x + 0.5) * sx - 0.5;
          const double v = (y + 0.5) * sy - 0.5;
          const int u0 = static_cast<int>(std::floor(u));
          const int v0 = static_cast<int>(std::floor(v));
          const double fu = u - u0;
          const double fv = v - v0;
          value = (texel(u0, v0, c) * (1 - fu) + texel(u0 + 1, v0, c) * fu) * (1 - fv) +
                  (texel(u0, v0 + 1, c) * (1 - fu) + texel(u0 + 1, v0 + 1, c) * fu) * fv;
        }
        out.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(size) +
                    static_cast<std::size_t>(x)) *
                       static_cast<std::size_t>(channels) +
                   static_cast<std::size_t>(c)] =
            static_cast<std::uint8_t>(std::clamp(std::lround(value), 0l, 255l));
      }
    }
  }
  return out;
}

}  // namespace herd::scenes
