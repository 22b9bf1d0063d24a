#pragma once
// The studio's horse on its turntable: the model's coat made by the real TextureVariator from
// StudioState::coat() (the recipe's coat once a roll, the studio's layers over it with
// generate_over, so a slider remakes only those), its shape by the real SkeletonModifier (systems::ShapeJob,
// as the parade's SkinSystem does) from StudioState::skeleton(), the walk played on that shape
// (anim::CrowdPaletteJob) and drawn by the crowd renderer as a crowd of one, with the bones over
// it when asked. Remade only when the state's revisions change. Needs the GL context current.

#include <cstdint>
#include <filesystem>
#include <memory>

#include "herd/anim/result.hpp"
#include "herd/render/context.hpp"
#include "herd/render/crowd_renderer.hpp"
#include "herd/render/log.hpp"
#include "orbit.hpp"
#include "studio_state.hpp"
#include "vary.hpp"

namespace herd::scenes {

/// The part of the target the horse is framed in (pixels from the left edge), the rest being
/// under the panels.
struct ViewArea {
  float left = 0.0f;
  float right = 0.0f;  ///< 0: the target's width
};

/// What one update() remade.
struct StudioUpdate {
  bool coat = false;     ///< a new coat is on the horse
  bool preview = false;  ///< of which: at half size, while a slider is dragged
  bool shape = false;    ///< a new shape
  bool mask = false;     ///< a new mask to view
  double coat_ms = 0.0;  ///< the coat's making (waiting for the GPU), when remade
};

/// When update() runs: the frame it is for, and whether the coat must be the finished one (a
/// screenshot, an export) rather than a drag's preview.
struct StudioMoment {
  std::uint64_t frame = 0;
  bool settle = false;
};

class StudioScene {
 public:
  /// Prepares `source` (a model checked against the state's recipe) for coats of `texture_size`²:
  /// the variator, the renderer, the walk baked at its frames. An Error names the part.
  [[nodiscard]] static Result<std::unique_ptr<StudioScene>> create(VaryModel source, int texture_size,
                                                                   render::Logger& logger,
                                                                   const render::ContextInfo& info);
  StudioScene(const StudioScene&) = delete;
  StudioScene& operator=(const StudioScene&) = delete;
  ~StudioScene();

  /// Remakes the coat, the shape and (while the view shows it) the mask when `state` changed them.
  /// The studio's layers changed on consecutive frames (a slider dragged) are made at half the
  /// coat's size, a quarter of the work; the full coat follows on the first frame without a change,
  /// or at once when the moment asks to settle. An Error (the horse keeps what it had) when the
  /// GPU could not make one.
  Result<StudioUpdate> update(const StudioState& state, StudioMoment moment = {0, true});

  /// Draws the stage and the horse at the state's frame and turn into `target`, framed in `area`
  /// and seen through `orbit`, with the bones over it when the state asks.
  Status draw(const StudioState& state, const render::FrameTarget& target, const Orbit& orbit, ViewArea area);

  /// The coat on the horse (an RGBA8 GL texture with mips) and the texture panel's mask (an R8
  /// texture shown grey; 0 when there is none to show).
  [[nodiscard]] std::uint32_t coat_texture() const;
  [[nodiscard]] std::uint32_t mask_texture() const;
  /// The walk's frames (the scrubber's range) and how many it plays a second.
  [[nodiscard]] int walk_frames() const;
  [[nodiscard]] double frames_per_second() const;
  /// The model as checked.
  [[nodiscard]] const VaryModel& source() const;

  /// Writes the horse as `herd vary` writes one into `folder`: horse.png and horse.glb.
  Status export_horse(const std::filesystem::path& folder) const;

 private:
  struct State;
  explicit StudioScene(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace herd::scenes
