#pragma once
// How a parade runs (ParadeOptions), and the checks of them that need nothing loaded. The
// command line fills them in (scenes/commands/command_parade.cpp); the soak and the benchmarks
// fill them in by code.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "herd/anim/result.hpp"
#include "herd/render/coat_encoder.hpp"
#include "herd/systems/variation_system.hpp"

namespace herd::scenes {

/// Where the frames go.
enum class DisplayMode : std::uint8_t {
  automatic,  ///< a window when a display exists (glfwInit succeeds), headless otherwise
  headless,   ///< EGL, offscreen target
  window,     ///< GLFW window; an Error when there is no display
};

/// "auto", "headless" or "window".
[[nodiscard]] std::string_view to_string(DisplayMode mode);

/// What the camera shows (issue 17 §3).
enum class View : std::uint8_t {
  side,   ///< a few lanes from the side, the horses life-size across the frame
  field,  ///< a wide plain of many lanes from high up at three-quarter view, near to far
};

/// "side" or "field".
[[nodiscard]] std::string_view to_string(View view);

/// A frame size in pixels.
struct FrameSize {
  int width = 1280;
  int height = 720;
};

/// Largest frame side, and most pixels a frame may have: a 16384² frame took 4.5 GB, so the
/// whole frame is bounded too (8192², about 1.1 GB with its targets and read-back).
inline constexpr int max_frame_edge = 16384;
inline constexpr std::int64_t max_frame_pixels = std::int64_t{8192} * 8192;
/// Most horses in a parade (100,000 took 3.8 GB; 10,000 stay well under 2 GB).
inline constexpr int max_parade_horses = 10000;

/// "WxH" (e.g. "1280x720") as a frame size; an Error naming the text otherwise (the limits are
/// check_frame_size()'s). The command line's --size and the CLI fuzz target read it so.
[[nodiscard]] Result<FrameSize> parse_frame_size(std::string_view text);

/// Checks a frame size against the limits above; an Error "size WxH: reason" otherwise.
[[nodiscard]] Status check_frame_size(FrameSize size);

/// How a parade runs. Zero means "the default" where noted.
struct ParadeOptions {
  DisplayMode display = DisplayMode::automatic;
  View view = View::side;
  int horses = 9;                ///< 1 .. 100000
  std::uint64_t seed = 1;        ///< run seed: horse n is rolled from horse_seed(seed, n)
  std::uint64_t frames = 0;      ///< frames the caller means to run (0 = endless); reported only
  std::filesystem::path out;     ///< where the caller writes frames; reported only
  std::filesystem::path model;   ///< skinned glTF with a walk clip; empty = the built-in horse
  std::filesystem::path recipe;  ///< recipe JSON; empty = the built-in parade recipe
  std::string clip;              ///< the clip to walk; empty = the recipe's, else anim::walk_clip's choice
  bool foot_lock = true;         ///< hold an in-place clip's feet on the ground (anim::lock_walk)
  FrameSize size;                ///< frame size (1 .. 16384 each way, within the GPU's limit)
  /// Samples a pixel of the drawn frame (1, 2, 4 or 8, within the GPU's limit): above 1 the
  /// horses' edges are antialiased (multisampling), resolved to one colour a pixel.
  int samples = 1;
  /// The largest coat edge (power of two, 16 .. 4096); 0 = automatic: 1024, or the base coat's
  /// width when that is smaller. Coats come in size classes from it down (coat_memory.hpp).
  int texture_size = 0;
  /// Bytes the coat arrays may take (--texture-budget): every horse a coat of the smallest class,
  /// the rest shared by the larger classes; when they are full, the farthest horses step down.
  std::uint64_t texture_budget = 512ull << 20;
  /// Coats in size classes that follow the screen; false: every coat texture_size² (one class, as
  /// the soak measures it).
  bool coat_classes = true;
  /// How a live horse keeps its coat: RGBA8, or encoded on the GPU into BC1 or BC7 as the last
  /// steps of its VariationJob (issue 18); the automatic coat size counts the format's bytes.
  render::CoatFormat coat_format = render::CoatFormat::rgba8;
  /// Procedural masks at 1/mask_scale of the coat's size (1, 2 or 4): faster coats, softer mask
  /// edges (render::VariatorConfig::mask_downscale).
  int mask_scale = 1;
  bool variations = true;  ///< false: every horse shows the base coat (nothing generated)
  /// Levels of detail (issue 17): the model gets anim::build_levels' chain and each horse draws
  /// the coarsest level whose error covers at most lod_error pixels; false: the full mesh always.
  bool lod = true;
  float lod_error = 1.0f;  ///< pixels, > 0
  bool cull = true;        ///< false: horses outside the view are drawn too
  /// With cull: the simulation computes no palette for a horse outside the view (its root only,
  /// to know). false: every palette every frame (a benchmark's baseline; the frames are the same).
  bool cull_palettes = true;
  /// Simulated seconds per frame = time_scale / frame_rate: > 1 walks faster, so horses recycle
  /// sooner (the soak's speed-up).
  double time_scale = 1.0;
  double frame_rate = 30.0;  ///< simulated frames per second
  bool render = true;        ///< false: simulation and variations only, nothing drawn (soak)
  /// Read every headless frame back (last_frame(), and an honest frame time: it waits for the GPU
  /// like a swap would). Window mode reads back only when true.
  bool capture = true;
  /// true: the resource manager and the variation budget run on simulated time (a ManualClock
  /// advanced by each frame's dt), so frames depend on the seed alone; false: the steady clock.
  bool simulated_clock = true;
  /// Make the first herd's coats in create() (every horse starts with its own coat), instead of
  /// within the per-frame budget over the first frames.
  bool warm_start = true;
  bool vsync = true;           ///< window mode: swap interval 1
  bool debug_context = false;  ///< GL debug context, debug output to the logger
  /// Coats spread over frames, two passes a frame: a recycle costs no frame a whole coat.
  systems::VariationBudget budget{.steps_per_frame = 2};
};

/// The options' plain checks, before anything is loaded: horses, frame size, mask scale, time
/// scale, frame rate and budget. An Error naming the option otherwise.
[[nodiscard]] Status check_parade_options(const ParadeOptions& options);

}  // namespace herd::scenes
