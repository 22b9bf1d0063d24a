#pragma once
// Coat textures on the GPU (issue 5 §4; seed ch. 8): the VariationSystem turns pending
// VariationComponents into textures through a render::TextureVariator, within a per-frame budget,
// and pre-generates the textures of the horses that come next, so a recycled horse gets its new
// coat on the frame it is recycled and recycling causes no frame hitch.
//
// Ownership of a coat texture: generate() makes a render target assigned to owner serial + 1; its
// handle goes into VariationComponent::texture (state ready). The horse's previous texture, if
// still held, goes back to the ResourceManager at the swap. A renderer may adopt a ready texture
// (copy it, release the handle, set texture = {}; see render_system.hpp); a game that draws by
// itself keeps the handles, and this system releases what it still holds in clear() and its
// destructor.
//
// A coat is a render::VariationJob of a few steps (one modifier's masks, a filter draw, the
// mipmaps). With VariationBudget::steps_per_frame == 0 a coat started in a frame is finished in
// it; with N > 0 at most N steps run a frame, so one coat is spread over several frames and no
// frame pays for a whole one (the recycle hitch of issue 5 §8).
//
// A frame's order of work (update()):
//   1. pending horses whose coat is made (pre-generated, or finished on an earlier frame) take it,
//      at no cost;
//   2. the other pending horses, lowest serial first: their coat's next steps, starting it if
//      needed, while the budget lasts;
//   3. pre-generation of serials next_serial .. next_serial + lookahead - 1, with what is left.
// The budget: at most max_per_frame coats started a frame (steps 2 and 3 together), at most
// steps_per_frame steps (when non-zero), and no step or coat starts once update() has spent
// `milliseconds` by the injected clock (the frame's first step always may, so a frame always
// makes progress while max_per_frame > 0).
//
// Determinism: a texture depends only on the horse's variation (rolled from its seed) and the
// texture size, so the same run seed gives the same textures bit for bit, however its steps
// are spread; the budget decides only on which frame a texture arrives (with a ManualClock,
// that too is fixed).
//
// A failed generation (a variation naming a mask the model lacks, a size past the GPU's limit)
// is logged once (a warning naming the horse's serial and the reason); the horse becomes ready
// with no texture (the base coat) and is not retried until it is rolled again.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "herd/ecs/concept.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/systems/components.hpp"
#include "herd/systems/horse_roller.hpp"
#include "herd/systems/recycle_system.hpp"

namespace herd::systems {

/// How much texture work one update() may do.
struct VariationBudget {
  int max_per_frame = 1;       ///< coats started per update(), at most (>= 0)
  double milliseconds = 12.0;  ///< no coat or step starts once update() has spent this long (clock)
  int lookahead = 2;           ///< textures pre-generated for the next serials (0 = none)
  /// Steps of coats (render passes: a modifier's masks, a filter draw, the mipmaps) per update(),
  /// at most; 0 = no limit: a coat started in a frame is finished in it.
  int steps_per_frame = 0;
};

/// What one update() did.
struct VariationFrameStats {
  int started = 0;                 ///< coats begun (the quantity max_per_frame bounds)
  int steps = 0;                   ///< coat steps run (the quantity steps_per_frame bounds)
  int generated = 0;               ///< textures finished for horses that were pending when begun
  int pregenerated = 0;            ///< textures finished that were begun ahead, for upcoming serials
  int adopted_from_lookahead = 0;  ///< pending horses that took a texture begun ahead
  int failed = 0;                  ///< generations that failed (horses made ready on the base coat)
  int disabled = 0;                ///< pending horses made ready on the base coat (enabled == false)
  int pending = 0;                 ///< pending horses left for later frames
  double milliseconds = 0.0;       ///< time update() took, by the injected clock
  /// Coats started, failed ones included.
  [[nodiscard]] int generations() const { return started; }
};

/// Counters over the system's life (clear() keeps them).
struct VariationTotals {
  std::uint64_t frames = 0;           ///< update() calls
  std::uint64_t generated = 0;        ///< for pending horses
  std::uint64_t pregenerated = 0;     ///< ahead of time
  std::uint64_t steps = 0;            ///< coat steps run
  std::uint64_t lookahead_hits = 0;   ///< pending horses served by a pre-generated texture
  std::uint64_t lookahead_waste = 0;  ///< pre-generated textures released unused
  std::uint64_t failed = 0;           ///< failed generations (each logged once)
  std::uint64_t released = 0;         ///< textures this system gave back to the ResourceManager
  double milliseconds = 0.0;          ///< time spent in update()
};

/// Generates the horses' coat textures (VariationComponent) within a per-frame budget.
class VariationSystem {
 public:
  /// A system generating `texture_size`² textures of `model` through `variator` (a horse whose
  /// VariationComponent::coat_size is set gets its coat at that size); `resources` is
  /// the variator's ResourceManager. `roller` rolls the upcoming serials for pre-generation (the
  /// run's, Simulation::roller(), so they are the horses the RecycleSystem will make).
  /// `clock` times the budget; `logger` gets the failures. All references must outlive the
  /// system, and the GL context must be current whenever it is used (destructor included).
  /// `enabled == false`: nothing is generated, every horse shows the base coat.
  VariationSystem(render::TextureVariator& variator, const render::PreparedModel& model,
                  render::ResourceManager& resources, render::Clock& clock, render::Logger& logger,
                  int texture_size, HorseRoller roller, VariationBudget budget = {}, bool enabled = true);
  VariationSystem(const VariationSystem&) = delete;
  VariationSystem& operator=(const VariationSystem&) = delete;
  /// clear().
  ~VariationSystem();

  /// Runs one frame's texture work over every VariationComponent of `registry` (see the header
  /// comment); `next_serial` is the number the next new horse gets (Simulation::next_serial(),
  /// after this frame's recycling).
  template <class R>
  requires ecs::RegistryFor<R, VariationComponent> VariationFrameStats update(R& registry,
                                                                              std::uint64_t next_serial) {
    pending_.clear();
    registry.template view<VariationComponent>().each([this](auto, VariationComponent& v) {
      if (v.state == ComponentState::pending) pending_.push_back(&v);
    });
    return update_pending(pending_, next_serial);
  }

  /// update()'s work on the pending horses `pending` (any order; every one must be pending),
  /// for callers that keep their components elsewhere.
  VariationFrameStats update_pending(std::span<VariationComponent* const> pending, std::uint64_t next_serial);

  /// Releases every texture this system holds: the pre-generated ones and those it gave to
  /// horses that are still held (handles adopted by a renderer are already released). Horses
  /// keep their TextureIds, which then look up as null.
  void clear();

  /// The render target of a texture, nullptr when `id` is none or no longer held.
  [[nodiscard]] const render::RenderTarget* texture(TextureId id) const;

  /// Whether textures are generated at all.
  [[nodiscard]] bool enabled() const { return enabled_; }
  /// The budget.
  [[nodiscard]] const VariationBudget& budget() const { return budget_; }
  /// Edge of the generated textures in texels.
  [[nodiscard]] int texture_size() const { return texture_size_; }
  /// Pre-generated textures waiting for their horse.
  [[nodiscard]] std::size_t pregenerated_count() const;
  /// Coats begun and not finished yet.
  [[nodiscard]] std::size_t in_progress_count() const;
  /// Counters so far.
  [[nodiscard]] const VariationTotals& totals() const { return totals_; }

 private:
  // A coat for one serial: in the making (job) or made (handle; 0 when its generation failed, so
  // the failure is neither retried nor logged twice).
  struct Work {
    std::uint64_t seed = 0;
    bool ahead = false;  // begun before its horse was pending (pre-generation)
    std::optional<render::VariationJob> job;
    render::TargetHandle handle;
  };
  using WorkMap = std::map<std::uint64_t, Work>;

  [[nodiscard]] bool may_step(int steps, render::Microseconds start) const;
  [[nodiscard]] bool may_start(int started, int steps, render::Microseconds start) const;
  // Begins serial's coat at size²; the entry, or work_.end() when it could not begin (made failed).
  WorkMap::iterator begin_work(std::uint64_t serial, std::uint64_t seed,
                               const render::TextureVariation& variation, int size, bool ahead,
                               VariationFrameStats& frame);
  // Runs the entry's steps while the budget lasts; true when the coat is made (or failed).
  bool run_work(std::uint64_t serial, Work& work, int& steps, render::Microseconds start,
                VariationFrameStats& frame);
  void log_failure(std::uint64_t serial, bool ahead, const std::string& reason) const;
  void drop(Work& work);
  void give(VariationComponent& horse, render::TargetHandle handle);
  bool release(render::TargetHandle handle);
  void prune_issued();

  render::TextureVariator* variator_;
  const render::PreparedModel* model_;
  render::ResourceManager* resources_;
  render::Clock* clock_;
  render::Logger* logger_;
  int texture_size_;
  HorseRoller roller_;
  VariationBudget budget_;
  bool enabled_;
  WorkMap work_;                              // by serial: coats in the making or made ahead
  std::vector<render::TargetHandle> issued_;  // handed to horses, maybe adopted since
  std::size_t issued_pruned_size_ = 0;        // issued_.size() after the last prune
  std::vector<VariationComponent*> pending_;  // update()'s scratch
  std::vector<VariationComponent*> order_;    // update_pending()'s, by serial
  VariationTotals totals_;
};

}  // namespace herd::systems
