#pragma once
// The parade (issue 5 §5; seed 8.2): a herd of horses walking across a side view, each with its
// own coat and shape, recycled with a fresh variation when it leaves the scene, forever. A Parade
// owns everything a frame needs (GL context, resource manager, texture variator, crowd renderer,
// simulation, registry and the systems) and runs one frame per step():
//   Simulation::step → VariationSystem::update → RenderSystem::draw (offscreen or the window).
// `herd parade` drives it; `herd soak` drives it with recycling sped up. Everything is checked in
// create() (sizes, recipe, model, recipe against model, GL limits), so a bad input is one Error
// line before anything is written.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/context.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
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

/// A frame size in pixels.
struct FrameSize {
  int width = 1280;
  int height = 720;
};

/// Parses "WxH" (e.g. "1280x720"); an Error naming the text otherwise. Sizes are checked later.
[[nodiscard]] Result<FrameSize> parse_frame_size(std::string_view text);

/// Largest frame side, and most pixels a frame may have: a 16384² frame took 4.5 GB, so the
/// whole frame is bounded too (8192², about 1.1 GB with its targets and read-back).
inline constexpr int max_frame_edge = 16384;
inline constexpr std::int64_t max_frame_pixels = std::int64_t{8192} * 8192;
/// Most horses in a parade (100,000 took 3.8 GB; 10,000 stay well under 2 GB).
inline constexpr int max_parade_horses = 10000;

/// Checks a frame size against the limits above; an Error "size WxH: reason" otherwise.
[[nodiscard]] Status check_frame_size(FrameSize size);

/// How a parade runs. Zero means "the default" where noted.
struct ParadeOptions {
  DisplayMode display = DisplayMode::automatic;
  int horses = 9;                    ///< 1 .. 100000
  std::uint64_t seed = 1;            ///< run seed: horse n is rolled from horse_seed(seed, n)
  std::uint64_t frames = 0;          ///< frames the caller means to run (0 = endless); reported only
  std::filesystem::path out;         ///< where the caller writes frames; reported only
  std::filesystem::path model;       ///< skinned glTF with a walk clip; empty = the built-in horse
  std::filesystem::path recipe;      ///< recipe JSON; empty = the built-in parade recipe
  FrameSize size;                    ///< frame size (1 .. 16384 each way, within the GPU's limit)
  /// Coat texture edge (power of two, 16 .. 4096); 0 = automatic: 1024, halved until the texture
  /// array (one layer per horse, full mips) fits texture_memory (at least 64).
  int texture_size = 0;
  std::uint64_t texture_memory = 512ull << 20;  ///< bytes the texture array may take
  /// Procedural masks at 1/mask_scale of the coat's size (1, 2 or 4): faster coats, softer mask
  /// edges (render::VariatorConfig::mask_downscale).
  int mask_scale = 1;
  bool variations = true;  ///< false: every horse shows the base coat (nothing generated)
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

/// What one step() took (milliseconds of wall time) and did.
struct FrameTimings {
  double total_ms = 0.0;       ///< the whole step
  double simulation_ms = 0.0;  ///< Simulation::step
  double variation_ms = 0.0;   ///< VariationSystem::update
  double render_ms = 0.0;      ///< RenderSystem::draw, the readback and (window) the swap
  std::uint64_t recycled = 0;  ///< horses recycled this frame
  systems::VariationFrameStats variation;
};

/// Counters so far.
struct ParadeCounters {
  std::uint64_t frames = 0;
  std::uint64_t recycles = 0;              ///< horses recycled (re-rolled and sent back)
  std::uint64_t variations_generated = 0;  ///< textures generated (for pending horses + ahead of time)
  std::uint64_t generated = 0;             ///< of which for pending horses
  std::uint64_t pregenerated = 0;          ///< of which ahead of time, for the serials next in line
  std::uint64_t pending = 0;               ///< horses whose coat is not made yet (now)
  std::uint64_t lookahead_hits = 0;        ///< recycled horses served by a pre-generated texture
  std::uint64_t failed = 0;                ///< failed generations
  std::uint64_t layer_copies = 0;          ///< textures copied into the renderer's layers
  std::uint64_t filter_programs = 0;       ///< colour filter programs compiled (kept for the run)
};

/// Median and p99 of a series of frame times, in constant memory (log-spaced histogram: values
/// come back within 0.5 % of the exact order statistic); min, max and mean are exact.
class FrameTimeHistogram {
 public:
  void add(double milliseconds);
  [[nodiscard]] std::uint64_t count() const { return count_; }
  /// The q-quantile (0..1), nearest rank; 0 when empty.
  [[nodiscard]] double quantile(double q) const;
  [[nodiscard]] double mean() const { return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_); }
  [[nodiscard]] double min() const { return count_ == 0 ? 0.0 : min_; }
  [[nodiscard]] double max() const { return count_ == 0 ? 0.0 : max_; }

 private:
  static constexpr double lowest = 1e-3;  // ms; smaller values land in bucket 0
  static constexpr double ratio = 1.01;   // bucket width: 1 % (its midpoint is within 0.5 %)
  static constexpr std::size_t buckets = 1700;  // up to 1e-3 · 1.01^1700 ≈ 2e4 ms
  std::array<std::uint64_t, buckets> counts_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

/// A run's summary (what stats.json holds besides the options).
struct ParadeStats {
  std::uint64_t frames = 0;
  double frame_ms_median = 0.0;
  double frame_ms_p99 = 0.0;
  double frame_ms_mean = 0.0;
  double frame_ms_max = 0.0;
  double simulation_ms_median = 0.0;
  double variation_ms_median = 0.0;
  double render_ms_median = 0.0;
  ParadeCounters counters;
  std::uint64_t texture_array_bytes = 0;  ///< the renderer's coat layers, mips included
  std::uint64_t resource_bytes = 0;       ///< the resource manager's live render targets (all states)
  std::uint64_t texture_bytes = 0;        ///< both
  std::uint64_t resource_bytes_peak = 0;  ///< highest resource_bytes seen after a frame
  render::ResourceStats resources;
};

/// The running parade. Not copyable or movable (the systems point into it). Needs its own thread
/// (the GL context is current on the thread that created it).
class Parade {
 public:
  /// Checks the options, loads the recipe and model, creates the context and everything else and
  /// spawns the horses. An Error (one line naming the file, the field and the reason) for a bad
  /// option, recipe or model, or a GPU that cannot do it; nothing is left behind then. `logger`
  /// must outlive the parade.
  [[nodiscard]] static Result<std::unique_ptr<Parade>> create(const ParadeOptions& options,
                                                              render::Logger& logger);
  Parade(const Parade&) = delete;
  Parade& operator=(const Parade&) = delete;
  ~Parade();

  /// Runs one frame. An Error when the frame could not be drawn or read back (the parade can go
  /// on); a shape or texture that could not be made is logged and that horse keeps its old one.
  Result<FrameTimings> step();

  /// Window mode: the user closed the window or pressed Esc. Always false headless.
  [[nodiscard]] bool should_close() const;

  /// The options as resolved (display mode, texture size filled in).
  [[nodiscard]] const ParadeOptions& options() const;
  /// The model's name in messages ("built-in horse" or the file).
  [[nodiscard]] const std::string& model_name() const;
  /// The recipe's name ("parade.json" for the built-in one).
  [[nodiscard]] const std::string& recipe_name() const;
  /// The driver.
  [[nodiscard]] const render::ContextInfo& context_info() const;
  /// The resource manager's counters.
  [[nodiscard]] const render::ResourceStats& resource_stats() const;
  /// Frames, recycles, variations.
  [[nodiscard]] ParadeCounters counters() const;
  /// Layers of the texture array (base layer included) and their bytes.
  [[nodiscard]] int texture_layers() const;
  [[nodiscard]] std::uint64_t texture_array_bytes() const;
  /// The last frame read back (rows top to bottom, RGBA8); empty before the first captured frame.
  [[nodiscard]] const anim::Image& last_frame() const;
  /// The summary so far.
  [[nodiscard]] ParadeStats stats() const;

 private:
  struct State;
  explicit Parade(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// The run as JSON (what `herd parade --out` writes as stats.json): frame times (median, p99,
/// mean, max, per stage), variations generated, recycles, texture memory, resource manager
/// counters, the options and the renderer.
[[nodiscard]] std::string parade_report_json(const Parade& parade, int indent = 2);

/// FNV-1a (64-bit) over an image's size, channel count and pixels: equal frames, equal hashes.
[[nodiscard]] std::uint64_t frame_hash(const anim::Image& image);

/// Resamples an 8-bit image to size × size (box filter when shrinking, bilinear when growing).
[[nodiscard]] anim::Image resize_square(const anim::Image& image, int size);

/// Bytes of a size² RGBA8 texture with its full mip chain.
[[nodiscard]] std::uint64_t mipmapped_rgba8_bytes(int size);

}  // namespace herd::scenes
