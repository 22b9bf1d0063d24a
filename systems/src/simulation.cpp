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
      skin_(assets_->skeleton, assets_->walk_speed, &assets_->gait, &assets_->clip),
      movement_(scene),
      animation_(assets_->skeleton, assets_->baked, assets_->root_velocity, assets_->model_yaw) {}

Result<Simulation> Simulation::create(const anim::RawSkeleton& skeleton, const anim::RawClip& walk,
                                      const SceneConfig& scene, RollFunction roll, int baked_frames,
                                      const WalkOptions& options) {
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
  Result<anim::Gait> gait = anim::analyse_gait(assets->skeleton, assets->clip, {.forward = options.forward});
  if (!gait) return Error{gait.error().message};
  assets->gait = std::move(*gait);
  if (options.ground) assets->gait.ground = *options.ground;
  const std::string named = "clip '" + assets->clip.name() + "'";
  if (anim::has_horse_legs(assets->skeleton)) {
    // The horse contract: its root motion along +Z, as the contract's walk is made.
    if (options.speed)
      return Error{named + ": speed: the horse's walk moves its root; a speed is for a clip in place"};
    const int root = assets->skeleton.find_joint("root");
    assets->root_velocity = anim::root_velocity(assets->clip, root);
    if (!(assets->root_velocity.z > 0.0f))
      return Error{"clip " + assets->clip.name() + ": the root does not move forward (+Z)"};
    assets->walk_speed = assets->root_velocity.z;
  } else {
    const anim::Gait& g = assets->gait;
    const glm::vec3 f = g.forward;
    assets->model_yaw = std::atan2(-f.x, f.z);
    if (g.root_motion) {
      if (options.speed)
        return Error{named + ": speed: the clip moves its root; a speed is for a clip in place"};
      assets->root_velocity = g.root_velocity;
      assets->walk_speed = glm::dot(g.root_velocity, f);
    } else {
      assets->walk_speed = options.speed ? *options.speed : g.speed;
    }
    if (!(assets->walk_speed > 0.0f)) {
      return Error{named + (g.moves
                                ? ": walks backwards along its forward axis " + anim::forward_name(f)
                                : ": does not walk (its feet stay where they are); choose a walking clip or "
                                  "give the recipe a \"speed\"")};
    }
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
