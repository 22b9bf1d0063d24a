// png_probe FILE [X0 Y0 X1 Y1 R G B]...: what check_png.cmake asks of a picture a `herd` run
// wrote. Prints "size WxHxC", then for each query the pixels of colour (R, G, B) in the
// rectangle [X0, X1) x [Y0, Y1) (row 0 at the top) as "count N".
// png_probe FILE --mean X0 Y0 X1 Y1: prints "size WxHxC", then the rectangle's mean colour as
// "mean R G B" (whole numbers). Exit 1 when the file cannot be read or a query is malformed.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "herd/render/image_io.hpp"

namespace {

// Calls visit(first channel of the pixel) for each pixel of `im` in the rectangle
// [x0, x1) x [y0, y1), clipped to the picture.
template <class Visit>
void for_each_pixel(const herd::anim::Image& im, int x0, int y0, int x1, int y1, Visit visit) {
  for (int y = std::max(y0, 0); y < std::min(y1, im.height); ++y) {
    for (int x = std::max(x0, 0); x < std::min(x1, im.width); ++x) {
      const std::size_t at =
          (static_cast<std::size_t>(y) * static_cast<std::size_t>(im.width) + static_cast<std::size_t>(x)) *
          static_cast<std::size_t>(im.channels);
      visit(&im.pixels[at]);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool mean = argc == 7 && std::string(argv[2]) == "--mean";
  if (argc < 2 || (!mean && (argc - 2) % 7 != 0)) {
    std::fprintf(stderr, "usage: png_probe FILE [X0 Y0 X1 Y1 R G B]...\n");
    return 1;
  }
  herd::Result<herd::anim::Image> image = herd::render::load_image(argv[1]);
  if (!image) {
    std::fprintf(stderr, "png_probe: %s\n", image.error().message.c_str());
    return 1;
  }
  const herd::anim::Image& im = *image;
  std::printf("size %dx%dx%d\n", im.width, im.height, im.channels);
  if (mean) {
    int v[4];
    for (int i = 0; i < 4; ++i) v[i] = std::atoi(argv[3 + i]);
    double sum[3] = {0.0, 0.0, 0.0};
    long count = 0;
    for_each_pixel(im, v[0], v[1], v[2], v[3], [&](const std::uint8_t* pixel) {
      for (int c = 0; c < 3 && c < im.channels; ++c) sum[c] += pixel[c];
      ++count;
    });
    if (count == 0 || im.channels < 3) {
      std::fprintf(stderr, "png_probe: --mean: an empty rectangle or a grey picture\n");
      return 1;
    }
    std::printf("mean %.0f %.0f %.0f\n", sum[0] / count, sum[1] / count, sum[2] / count);
    return 0;
  }
  for (int q = 2; q + 7 <= argc; q += 7) {
    int v[7];
    for (int i = 0; i < 7; ++i) v[i] = std::atoi(argv[q + i]);
    long count = 0;
    for_each_pixel(im, v[0], v[1], v[2], v[3], [&](const std::uint8_t* pixel) {
      if (im.channels >= 3 && pixel[0] == v[4] && pixel[1] == v[5] && pixel[2] == v[6]) ++count;
    });
    std::printf("count %ld\n", count);
  }
  return 0;
}
