#include "herd/systems/simulation.hpp"

#include <cmath>
#include <string>

#include "herd/anim/horse.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/anim/locomotion.hpp"

namespace herd::systems {

Simulation::Simulation(std::unique_ptr<const SimulationAssets> assets, const SceneConfig& scene,
                       RollFunction roll)
    : assets_(std::move(assets)),
      scene_(scene),
      roller_(std::move(roll), scene.seed),
      recycle_(scene, roller_, 0),
      skin_(assets_->skeleton, assets_->root_velocity.z),
      movement_(scene),
      animation_(assets_->skeleton, assets_->baked, assets_->root_velocity) {}

Result<Simulation> Simulation::create(const anim::RawSkeleton& skeleton, const anim::RawClip& walk,
                                      const SceneConfig& scene, RollFunction roll, int baked_frames) {
  if (!std::isfinite(scene.start_z) || !std::isfinite(scene.end_z) || !(scene.start_z < scene.end_z)) {
    return Error{"scene: start_z must be finite and below end_z"};
  }
  if (scene.lanes == 0) return Error{"scene: lanes must be at least 1"};
  if (!std::isfinite(scene.spacing) || !(scene.spacing > 0.0f))
    return Error{"scene: spacing must be positive"};
  if (!roll) return Error{"scene: no roll function"};
  auto assets = std::make_unique<SimulationAssets>();
  Result<anim::Skeleton> built = anim::build_skeleton(skeleton);
  if (!built) return Error{built.error().message};
  assets->skeleton = std::move(*built);
  Result<anim::Clip> clip = anim::build_clip(walk, assets->skeleton);
  if (!clip) return Error{clip.error().message};
  assets->clip = std::move(*clip);
  Result<anim::BakedClip> baked = anim::bake_clip(assets->clip, assets->skeleton, baked_frames);
  if (!baked) return Error{baked.error().message};
  assets->baked = std::move(*baked);
  const int root = assets->skeleton.find_joint("root");
  assets->root_velocity = anim::root_velocity(assets->clip, root < 0 ? 0 : root);
  if (!(assets->root_velocity.z > 0.0f)) {
    return Error{"clip " + assets->clip.name() + ": the root does not move forward (+Z)"};
  }
  return Simulation(std::move(assets), scene, std::move(roll));
}

Result<Simulation> Simulation::create_builtin(const SceneConfig& scene) {
  const anim::RawSkeleton skeleton = anim::build_horse_skeleton();
  Result<anim::RawClip> walk = anim::build_walk_clip(skeleton);
  if (!walk) return Error{walk.error().message};
  Result<Recipe> recipe = builtin_recipe();
  if (!recipe) return Error{recipe.error().message};
  return create(skeleton, *walk, scene, recipe_roller(std::move(*recipe)));
}

}  // namespace herd::systems
