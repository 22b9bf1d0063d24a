#pragma once
// The horse's components (issue 5 §1): plain data, no behaviour. The systems in this folder read
// and write them; any registry modelling herd::ecs::RegistryFor stores them.
//
// A horse is an entity with all five. Who writes what, per frame:
//   RecycleSystem   VariationComponent, SkinComponent (a fresh roll), Transform (back to the start)
//   SkinSystem      SkinComponent's derived part (rest pose, locomotion), Movement::speed
//   MovementSystem  Transform::position, AnimationComponent::rate (cadence follows real speed)
//   AnimationSystem AnimationComponent::phase and the caller's palette buffer
//   VariationSystem VariationComponent::texture / state (texture generation on the GPU)
//   RenderSystem    VariationComponent::texture (adopts ready textures into its layers: {} after)

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/locomotion.hpp"
#include "herd/anim/skeleton_modifier.hpp"
#include "herd/render/variation.hpp"
#include "herd/systems/horse_roll.hpp"

namespace herd::systems {

/// A coat texture, named by the resource manager's handle id (render::TargetHandle{id}); 0 = none.
/// Kept opaque here so the components do not pull GL headers in.
struct TextureId {
  std::uint64_t id = 0;
  explicit operator bool() const { return id != 0; }
  friend bool operator==(TextureId, TextureId) = default;
};

/// Where a derived part of a component stands relative to its inputs.
enum class ComponentState : std::uint8_t {
  pending,  ///< the inputs changed (new roll); the owning system has not caught up yet
  ready,    ///< derived data matches the inputs
};

/// The horse's coat: which roll it is and the texture made from it.
struct VariationComponent {
  std::uint64_t serial = 0;            ///< horse number in the run: seed = horse_seed(run seed, serial)
  std::uint64_t seed = 0;              ///< the roll's seed
  std::size_t subsystem_index = 0;     ///< index into the recipe's subsystems
  std::string subsystem;               ///< its name ("bay", ...)
  std::vector<RolledValue> values;     ///< every rolled parameter (reports)
  render::TextureVariation variation;  ///< what the VariationSystem renders
  /// The texture on show. While state is pending it is the previous roll's (or none): the
  /// VariationSystem swaps the new one in and gives the old one back. None while ready means the
  /// base coat, or that a renderer adopted the texture (RenderSystem: copied into its layer).
  TextureId texture;
  ComponentState state = ComponentState::pending;
  /// The edge its coat is made at; 0: the VariationSystem's texture size. A renderer with coat
  /// size classes sets it, and the state to pending, to have the same coat made at another size
  /// (RenderSystem::set_coat_classes); a new roll starts at 0.
  int coat_size = 0;
};

/// The horse's shape: the rolled modifier (input) and what the SkinSystem derives from it.
struct SkinComponent {
  ShapeValues shape;                ///< rolled shape values (input)
  anim::SkeletonModifier modifier;  ///< rolled skeleton modifier (input)
  /// Derived: the modified rest pose, structure-of-arrays (what CrowdPaletteJob reads). Rest
  /// rotations are not kept: the walk's rotations are absolute.
  std::vector<glm::vec3> rest_translations;
  std::vector<glm::vec3> rest_scales;
  anim::Locomotion locomotion;  ///< derived: leg ratios, ground offset, stride scale
  ComponentState state = ComponentState::pending;
};

/// The horse's walk cycle.
struct AnimationComponent {
  std::uint32_t clip = 0;  ///< index of the clip among the simulation's clips (one: the walk)
  float phase = 0.0f;      ///< position in the cycle, [0, 1)
  float rate = 1.0f;       ///< playback rate (1 = as authored); the MovementSystem sets it
  std::uint32_t slot = 0;  ///< this horse's slot in the frame's palette buffer
};

/// Where the horse is: ground position and heading.
struct Transform {
  glm::vec3 position{0.0f};  ///< metres, world space (the root joint's ground point)
  float heading = 0.0f;      ///< radians about +Y; 0 faces +Z
};

/// How the horse moves.
struct Movement {
  float speed = 0.0f;      ///< walking speed at rate 1 (m/s): the clip's speed × stride scale
  std::uint32_t lane = 0;  ///< lane index in the scene
};

}  // namespace herd::systems
