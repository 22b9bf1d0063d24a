#pragma once
// The parade (issue 5 §5; seed 8.2): a herd of horses walking across a side view, each with its
// own coat and shape, recycled with a fresh variation when it leaves the scene, forever. This
// file is the wiring and the loop; its parts live beside it: the options (parade_options.hpp),
// the model's inspection (parade_model.hpp), the stage and camera (stage.hpp), the coats' memory
// (coat_memory.hpp), frame times (frame_stats.hpp), images (frame_image.hpp) and the report,
// stats.json (parade_report.hpp). The command line is scenes/commands/command_parade.cpp. A Parade
// owns everything a frame needs (GL context, resource manager, texture variator, crowd renderer,
// simulation, registry and the systems) and runs one frame per step():
//   Simulation::step → VariationSystem::update → RenderSystem::draw (offscreen or the window).
// `herd parade` drives it; `herd soak` drives it with recycling sped up. Everything is checked in
// create() (sizes, recipe, model, recipe against model, GL limits), so a bad input is one Error
// line before anything is written.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "frame_stats.hpp"
#include "herd/anim/foot_lock.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/context.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/systems/variation_system.hpp"
#include "parade_options.hpp"

namespace herd::scenes {

/// What one step() took (milliseconds of wall time) and did.
struct FrameTimings {
  double total_ms = 0.0;       ///< the whole step
  double simulation_ms = 0.0;  ///< Simulation::step
  double variation_ms = 0.0;   ///< VariationSystem::update
  double render_ms = 0.0;      ///< RenderSystem::draw, the readback and (window) the swap
  // The split of simulation_ms and render_ms (the last frame's draw, headless or into the window):
  double palettes_ms = 0.0;    ///< of simulation_ms: phases and palettes (Simulation::palettes_ms)
  double select_ms = 0.0;      ///< of render_ms: coat adoption, culling and level choice
  double submit_ms = 0.0;      ///< of render_ms: the draws as the CPU issues them
  double finish_ms = 0.0;      ///< of render_ms: waiting for the GPU to finish the frame
  double readback_ms = 0.0;    ///< of render_ms: reading the saved frame back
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

/// One coat size class of the renderer (its arrays together).
struct CoatClassStats {
  int size = 0;                   ///< its coats' edge
  std::uint64_t layers = 0;       ///< layers of its arrays, their base layers included
  std::uint64_t capacity = 0;     ///< coats it holds
  std::uint64_t coats = 0;        ///< horses of the last frame showing a coat of it
  std::uint64_t layer_bytes = 0;  ///< one coat with its mips, in the coat format: a horse's bytes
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
  std::size_t culled = 0;                    ///< horses of the last frame outside the view
  std::size_t unposed = 0;                   ///< of those, horses whose palettes were not computed
  std::vector<std::size_t> drawn_per_level;  ///< horses of the last frame drawn at each level
  std::vector<CoatClassStats> coat_classes;  ///< largest first
  std::uint64_t coat_class_changes = 0;      ///< coats made again at another class's size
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
  /// The clip the horses walk.
  [[nodiscard]] const std::string& clip_name() const;
  /// What foot locking did to it (ParadeOptions::foot_lock).
  [[nodiscard]] const anim::WalkLock& foot_lock() const;
  /// The recipe's name ("parade.json" for the built-in one).
  [[nodiscard]] const std::string& recipe_name() const;
  /// The driver.
  [[nodiscard]] const render::ContextInfo& context_info() const;
  /// The resource manager's counters.
  [[nodiscard]] const render::ResourceStats& resource_stats() const;
  /// Frames, recycles, variations.
  [[nodiscard]] ParadeCounters counters() const;
  /// The coat size classes (largest first; none without a renderer).
  [[nodiscard]] std::vector<CoatClassStats> coat_classes() const;
  /// Layers of the coat arrays (base layers included) and their bytes.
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

}  // namespace herd::scenes
