// The built-in horse assembled: body (skeleton, mesh, atlas, weights), coat texture and masks,
// and the walk clip, as one Model with one mesh, one material and one clip.
#include <cassert>
#include <utility>

#include "herd/anim/horse.hpp"
#include "herd/anim/horse_coat.hpp"
#include "herd/anim/horse_walk.hpp"

namespace herd::anim {

Model build_horse(int coat_size) {
  HorseBody body = build_horse_body();
  HorseCoat coat = paint_horse_coat(body, coat_size);
  Result<RawClip> walk = build_walk_clip(body.skeleton);
  // The walk is built for this very skeleton; failing here is a bug in the builders, not bad data.
  assert(walk.has_value() && "build_horse: the walk clip must build on the built-in skeleton");

  Model model;
  model.skeleton = std::move(body.skeleton);
  Primitive primitive = std::move(body.mesh);
  primitive.material = 0;
  model.meshes.push_back(Mesh{"horse", {std::move(primitive)}});
  model.images.push_back(std::move(coat.base));
  model.materials.push_back(Material{"horse_coat", glm::vec4(1.0f), 0});
  model.masks.push_back(std::move(coat.coat_mask));
  model.masks.push_back(std::move(coat.mane_tail_mask));
  model.masks.push_back(std::move(coat.forehead_mask));
  if (walk.has_value()) model.clips.push_back(std::move(walk).value());
  return model;
}

}  // namespace herd::anim
