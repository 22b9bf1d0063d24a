#include "parade_options.hpp"

#include <cassert>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>

namespace herd::scenes {
namespace {

constexpr int max_horses = max_parade_horses;

[[maybe_unused]] bool power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

}  // namespace

std::string_view to_string(DisplayMode mode) {
  switch (mode) {
    case DisplayMode::automatic:
      return "auto";
    case DisplayMode::headless:
      return "headless";
    case DisplayMode::window:
      return "window";
  }
  return "auto";
}

std::string_view to_string(View view) { return view == View::field ? "field" : "side"; }

Result<FrameSize> parse_frame_size(std::string_view text) {
  const auto bad = [&] { return Error{"size '" + std::string(text) + "': expected WxH, e.g. 1280x720"}; };
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string_view::npos || x == 0 || x + 1 == text.size()) return bad();
  FrameSize size;
  const char* begin = text.data();
  const char* mid = begin + x;
  const char* end = begin + text.size();
  auto [w_end, w_error] = std::from_chars(begin, mid, size.width);
  auto [h_end, h_error] = std::from_chars(mid + 1, end, size.height);
  if (w_error != std::errc{} || w_end != mid || h_error != std::errc{} || h_end != end) return bad();
  return size;
}

Status check_frame_size(FrameSize size) {
  const std::string what = "size " + std::to_string(size.width) + "x" + std::to_string(size.height);
  if (size.width < 1 || size.height < 1 || size.width > max_frame_edge || size.height > max_frame_edge) {
    return Error{what + ": each side must be 1 to " + std::to_string(max_frame_edge)};
  }
  if (std::int64_t{size.width} * size.height > max_frame_pixels) {
    return Error{what + ": more than the limit of " + std::to_string(max_frame_pixels) +
                 " pixels (8192x8192)"};
  }
  return Ok{};
}

Status check_parade_options(const ParadeOptions& options) {
  if (options.horses < 1 || options.horses > max_horses)
    return Error{"horses: " + std::to_string(options.horses) + ": expected 1 to " +
                 std::to_string(max_horses)};
  if (Status size = check_frame_size(options.size); !size) return size.error();
  // The command line checked the texture size (cli::texture_size); within GL 4.5's limits.
  assert((options.texture_size == 0 || (power_of_two(options.texture_size) && options.texture_size >= 16 &&
                                        options.texture_size <= 4096)) &&
         "ParadeOptions::texture_size: 0 or a power of two from 16 to 4096");
  if (options.samples != 1 && options.samples != 2 && options.samples != 4 && options.samples != 8)
    return Error{"samples " + std::to_string(options.samples) + ": expected 1, 2, 4 or 8"};
  if (options.mask_scale != 1 && options.mask_scale != 2 && options.mask_scale != 4)
    return Error{"mask scale " + std::to_string(options.mask_scale) + ": expected 1, 2 or 4"};
  if (!std::isfinite(options.time_scale) || !(options.time_scale > 0.0) || options.time_scale > 1000.0)
    return Error{"time scale: expected a number above 0, at most 1000"};
  if (!std::isfinite(options.frame_rate) || !(options.frame_rate >= 1.0) || options.frame_rate > 1000.0)
    return Error{"frame rate: expected 1 to 1000"};
  if (!std::isfinite(options.lod_error) || !(options.lod_error > 0.0f) || options.lod_error > 1000.0f)
    return Error{"lod error: expected pixels above 0, at most 1000"};
  if (options.budget.max_per_frame < 0 || options.budget.lookahead < 0 ||
      options.budget.steps_per_frame < 0 || !(options.budget.milliseconds >= 0.0))
    return Error{
        "variation budget: max_per_frame, steps_per_frame, lookahead and milliseconds must not be negative"};

  return Ok{};
}

}  // namespace herd::scenes
