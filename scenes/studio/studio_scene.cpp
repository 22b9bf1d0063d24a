#include "studio_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "herd/anim/baked_clip.hpp"
#include "herd/anim/coat_atlas.hpp"
#include "herd/anim/crowd_palette_job.hpp"
#include "herd/anim/gait.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/line_overlay.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/systems/skin_system.hpp"

namespace herd::scenes {
namespace {

constexpr render::OwnerId coat_owner = 1;
constexpr render::OwnerId mask_owner = 2;
constexpr render::OwnerId recipe_owner = 3;
constexpr std::uint32_t coat_layer = 1;
// The renderer's second coat array: one layer of half the coat's size, for a drag's previews.
constexpr int preview_array = 1;
// The bones: a warm yellow that no coat, sky or grass shows.
constexpr glm::vec3 bone_colour{1.0f, 0.85f, 0.0f};

glm::vec3 translation_of(const glm::mat4& m) { return glm::vec3(m[3]); }

}  // namespace

struct StudioScene::State {
  VaryModel source;
  int texture_size = 0;
  render::SteadyClock clock;
  std::unique_ptr<render::ResourceManager> resources;
  std::optional<render::TextureVariator> variator;
  // A drag's previews: the same passes with their procedural masks at half the preview's size.
  std::optional<render::TextureVariator> preview_variator;
  std::optional<render::PreparedModel> prepared;
  std::optional<render::CrowdRenderer> renderer;
  std::optional<render::LineOverlay> bones;
  anim::BakedClip baked;
  float frames_per_second = 30.0f;

  // The model turned onto +Z and put in metres, its box's centre over the origin.
  glm::mat4 placement{1.0f};
  glm::vec3 forward{0.0f, 0.0f, 1.0f};  // the model's own
  float root_forward_at_bind = 0.0f;    // the root's bind position along it (model units)
  float height = 1.0f;                  // metres
  float length = 1.0f;                  // metres along the walk

  // What is on show, and the revisions it was made from (none yet: ~0): the recipe's coat, and
  // the studio's layers over it when there are any.
  render::TargetHandle recipe_coat;
  render::TargetHandle layered_coat;
  render::TargetHandle mask;
  std::uint64_t coat_revision = ~std::uint64_t{0};
  std::uint64_t recipe_revision = ~std::uint64_t{0};
  // Drags: the preview coats' size (0: none), whether one is on show, the frame the coat last changed.
  int preview_size = 0;
  bool preview_shown = false;
  std::optional<std::uint64_t> changed_on;
  std::uint64_t shape_revision = ~std::uint64_t{0};
  std::uint64_t mask_revision = ~std::uint64_t{0};
  anim::SkeletonModifier modifier;
  std::vector<anim::Transform> scratch;
  std::vector<glm::vec3> rest_translations;
  std::vector<glm::vec3> rest_scales;
  anim::Locomotion locomotion;

  std::vector<glm::mat4> model;
  std::vector<glm::mat4> palette;
  std::vector<glm::vec3> bone_points;

  // The view's frames: the stage as last drawn (for stage_camera) and the frame being made.
  std::optional<render::OffscreenTarget> stage;
  std::optional<render::OffscreenTarget> frame;
  std::optional<render::Camera> stage_camera;

  // Targets of the view's size, made again when it changes (the stage drawn again then too).
  Status ready_frames(int width, int height) {
    if (frame && frame->width() == width && frame->height() == height) return Ok{};
    Result<render::OffscreenTarget> made_stage = render::OffscreenTarget::create(width, height);
    if (!made_stage) return made_stage.error();
    Result<render::OffscreenTarget> made_frame = render::OffscreenTarget::create(width, height);
    if (!made_frame) return made_frame.error();
    stage.emplace(std::move(*made_stage));
    frame.emplace(std::move(*made_frame));
    stage_camera.reset();
    return Ok{};
  }

  ~State() {
    if (resources) {
      if (recipe_coat) resources->release(recipe_coat);
      if (layered_coat) resources->release(layered_coat);
      release_mask();
    }
  }
  // The coat on the horse (none before the first update).
  [[nodiscard]] render::TargetHandle shown_coat() const { return layered_coat ? layered_coat : recipe_coat; }
  // The mask goes back to the pool as the pool gave it: its channels as they are.
  void release_mask() {
    if (!mask) return;
    render::gl::show_red_as_grey(resources->get(mask)->texture, false);
    resources->release(mask);
    mask = {};
  }
};

StudioScene::StudioScene(std::unique_ptr<State> state) : state_(std::move(state)) {}
StudioScene::~StudioScene() = default;

Result<std::unique_ptr<StudioScene>> StudioScene::create(VaryModel source, int texture_size,
                                                         render::Logger& logger,
                                                         const render::ContextInfo& info) {
  auto s = std::make_unique<State>();
  s->texture_size = texture_size;
  // The base coat at the coat's size, as the parade keeps it: the renderer's layer 0 and the
  // layers it copies coats into are one size.
  anim::Image& base = source.model.images[source.base_image];
  if (base.width != texture_size || base.height != texture_size)
    base = anim::resize_image(base, texture_size, texture_size);
  s->resources = std::make_unique<render::ResourceManager>(s->clock, logger);
  Result<render::TextureVariator> variator = render::TextureVariator::create(*s->resources, info);
  if (!variator) return variator.error();
  s->variator.emplace(std::move(*variator));
  Result<render::TextureVariator> preview_variator =
      render::TextureVariator::create(*s->resources, info, {.mask_downscale = 2});
  if (!preview_variator) return preview_variator.error();
  s->preview_variator.emplace(std::move(*preview_variator));
  Result<render::PreparedModel> prepared = s->variator->prepare(source.model);
  if (!prepared) return Error{name_model(prepared.error().message, source.name)};
  s->prepared.emplace(std::move(*prepared));
  s->preview_size = texture_size >= 32 ? texture_size / 2 : 0;
  render::CrowdRendererConfig config{.texture_slots = 1, .texture_size = texture_size};
  if (s->preview_size > 0) config.more_coat_arrays.push_back({s->preview_size, 1});
  Result<render::CrowdRenderer> renderer = render::CrowdRenderer::create(source.model, logger, config);
  if (!renderer) return Error{name_model(renderer.error().message, source.name)};
  s->renderer.emplace(std::move(*renderer));
  Result<render::LineOverlay> bones = render::LineOverlay::create();
  if (!bones) return bones.error();
  s->bones.emplace(std::move(*bones));
  const int frames = walk_clip_frames(source.walk);
  Result<anim::BakedClip> baked = anim::bake_clip(source.walk, source.skeleton, frames);
  if (!baked) return Error{source.name + ": " + baked.error().message};
  s->baked = std::move(*baked);
  s->frames_per_second =
      source.walk.duration() > 0.0f ? static_cast<float>(frames) / source.walk.duration() : 30.0f;

  // Placed as the parade places it: forward onto +Z, in metres; here centred on the turntable.
  const anim::Bounds bounds = anim::model_bounds(source.model);
  const float metres = anim::metres_per_unit(bounds);
  s->forward = source.gait.forward;
  const float yaw = std::atan2(-s->forward.x, s->forward.z);
  const glm::mat4 turned =
      glm::rotate(glm::mat4(1.0f), yaw, glm::vec3(0, 1, 0)) * glm::scale(glm::mat4(1.0f), glm::vec3(metres));
  const glm::vec3 centre = glm::vec3(turned * glm::vec4(0.5f * (bounds.min + bounds.max), 1.0f));
  s->placement = glm::translate(glm::mat4(1.0f), glm::vec3(-centre.x, 0.0f, -centre.z)) * turned;
  const glm::vec3 extent = (bounds.max - bounds.min) * metres;
  s->height = std::max(extent.y, 0.01f);
  s->length = std::max(std::abs(s->forward.x) > 0.5f ? extent.x : extent.z, 0.01f);
  const glm::mat4 root_bind = glm::inverse(source.skeleton.inverse_binds()[0]);
  s->root_forward_at_bind = glm::dot(translation_of(root_bind), s->forward);

  const auto joints = static_cast<std::size_t>(source.skeleton.num_joints());
  s->scratch.resize(joints);
  s->rest_translations.resize(joints);
  s->rest_scales.resize(joints);
  s->model.resize(joints);
  s->palette.resize(joints);
  s->source = std::move(source);
  return std::unique_ptr<StudioScene>(new StudioScene(std::move(s)));
}

Result<StudioUpdate> StudioScene::update(const StudioState& state, StudioMoment moment) {
  State& s = *state_;
  StudioUpdate done;
  s.resources->update();
  if (state.shape_revision() != s.shape_revision) {
    s.shape_revision = state.shape_revision();
    s.modifier = state.skeleton();
    const systems::ShapeJob job{&s.source.skeleton, &s.modifier,   s.scratch,      s.rest_translations,
                                s.rest_scales,      &s.locomotion, &s.source.gait, &s.source.walk};
    // On an error the job leaves the horse as modelled; the message says why.
    if (Status shaped = job.run(); !shaped) return Error{"shape: " + shaped.error().message};
    done.shape = true;
  }
  const bool changed = state.coat_revision() != s.coat_revision;
  // A change on the frame after another is a drag: previews until it stops.
  const bool dragging =
      changed && !moment.settle && s.preview_size > 0 && s.changed_on && *s.changed_on + 1 >= moment.frame;
  // Finished once a whole frame has gone by without a change (a slider's changes come between
  // this frame's two updates), or at once when asked.
  const bool finish_preview =
      !changed && s.preview_shown && (moment.settle || *s.changed_on + 1 < moment.frame);
  if (changed || finish_preview) {
    if (changed) s.changed_on = moment.frame;
    s.coat_revision = state.coat_revision();
    const auto start = std::chrono::steady_clock::now();
    // The recipe's coat is made once a roll; the studio's layers, what a slider moves, over it.
    if (state.recipe_coat_revision() != s.recipe_revision || !s.recipe_coat) {
      Result<render::TargetHandle> made =
          s.variator->generate(*s.prepared, state.recipe_coat(), s.texture_size, recipe_owner);
      if (!made) return Error{"coat: " + made.error().message};
      if (s.recipe_coat) s.resources->release(s.recipe_coat);
      s.recipe_coat = *made;
      s.recipe_revision = state.recipe_coat_revision();
    }
    const render::TextureVariation layers = state.studio_layers();
    const bool preview = dragging && !layers.modifiers.empty();
    render::TargetHandle layered;
    if (!layers.modifiers.empty()) {
      Result<render::TargetHandle> over =
          (preview ? s.preview_variator : s.variator)
              ->generate_over(*s.prepared, s.resources->get(s.recipe_coat)->texture, layers,
                                    preview ? s.preview_size : s.texture_size, coat_owner);
      if (!over) return Error{"coat: " + over.error().message};
      layered = *over;
    }
    const render::TargetHandle shown = layered ? layered : s.recipe_coat;
    if (Status copied =
            s.renderer->set_layer(preview ? preview_array : 0, coat_layer, s.resources->get(shown)->texture);
        !copied) {
      if (layered) s.resources->release(layered);
      return Error{"coat: " + copied.error().message};
    }
    render::gl::finish();
    done.coat_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (s.layered_coat) s.resources->release(s.layered_coat);
    s.layered_coat = layered;
    s.preview_shown = preview;
    done.coat = true;
    done.preview = preview;
  }
  // The mask follows the texture panel only: a filter dragged leaves it as it is.
  if (state.view().view_texture && state.texture_revision() != s.mask_revision) {
    s.mask_revision = state.texture_revision();
    s.release_mask();
    if (std::optional<render::TextureModifier> spots = state.texture_modifier()) {
      Result<render::TargetHandle> mask = s.variator->mask(*s.prepared, *spots, s.texture_size, mask_owner);
      if (!mask) return Error{"mask: " + mask.error().message};
      s.mask = *mask;
      render::gl::show_red_as_grey(s.resources->get(s.mask)->texture);
    }
    done.mask = true;
  }
  return done;
}

Status StudioScene::draw(const StudioState& state, const render::FrameTarget& target, const Orbit& orbit,
                         ViewArea area) {
  State& s = *state_;
  const int frame = std::clamp(static_cast<int>(state.view().frame), 0, s.baked.num_frames() - 1);
  const anim::CrowdPaletteJob job{&s.baked,
                                  frame,
                                  s.source.skeleton.parents(),
                                  s.source.skeleton.inverse_binds(),
                                  s.rest_translations,
                                  s.rest_scales,
                                  &s.locomotion,
                                  s.model,
                                  s.palette};
  if (!job.run()) return Error{"pose: the walk does not fit the skeleton"};

  // The walk stays on the turntable: whatever the root moves forward is taken back.
  const float travelled = glm::dot(translation_of(s.model[0]), s.forward) - s.root_forward_at_bind;
  const glm::mat4 world =
      glm::rotate(glm::mat4(1.0f), glm::radians(state.view().turn_degrees), glm::vec3(0, 1, 0)) *
      s.placement * glm::translate(glm::mat4(1.0f), -travelled * s.forward);

  // Drawn into the area only: the panels cover the rest, and llvmpipe shades what it is given.
  const int left = std::clamp(static_cast<int>(area.left), 0, target.width - 1);
  const int right = area.right > area.left ? std::clamp(static_cast<int>(area.right), left + 1, target.width)
                                           : target.width;
  const render::FrameTarget view{target.framebuffer, right - left, target.height, target.x + left, target.y};
  render::SideCameraConfig side;
  side.aspect = static_cast<float>(view.width) / static_cast<float>(std::max(view.height, 1));
  side.scene_width = std::max(1.3f * s.length, 1.25f * s.height * side.aspect);
  side.look_height = 0.5f * s.height;
  side.eye_height = 0.65f * s.height;
  side.near_plane = 0.02f;
  const render::Camera base = render::side_camera(side);
  const render::Camera camera = orbit_camera(base, orbit_pivot(base, {0.0f, 0.5f * s.height, 0.0f}), orbit);

  const std::uint32_t layer = s.shown_coat() ? coat_layer : render::CrowdRenderer::base_layer;
  const std::uint8_t level = 0;
  const std::uint8_t array = s.preview_shown ? preview_array : 0;
  const render::Light light;
  const render::CrowdInstances one{s.palette, std::span(&world, 1), std::span(&layer, 1),
                                   std::span(&level, 1), std::span(&array, 1)};
  const render::CrowdInstances none{{}, {}, {}, {}};

  // The stage (sky and ground) is drawn once for a camera and kept: each frame starts from a copy
  // of it, the horse drawn over that, then shown in the window. A still camera saves its cost.
  if (Status ready = s.ready_frames(view.width, view.height); !ready) return ready;
  if (!s.stage_camera || s.stage_camera->view != camera.view ||
      s.stage_camera->projection != camera.projection) {
    if (Status drawn = s.renderer->draw(s.stage->frame_target(), camera, light, none); !drawn) return drawn;
    s.stage_camera = camera;
  }
  if (Status copied = s.stage->copy_to(*s.frame); !copied) return copied;
  if (state.view().horse) {
    if (Status drawn = s.renderer->draw(s.frame->frame_target(), camera, light, one, {.stage = false});
        !drawn)
      return drawn;
  }
  if (state.view().skeleton && state.view().horse) {
    s.bone_points.clear();
    const std::span<const int> parents = s.source.skeleton.parents();
    for (std::size_t j = 0; j < parents.size(); ++j) {
      if (parents[j] < 0) continue;
      s.bone_points.push_back(glm::vec3(world * glm::vec4(translation_of(s.model[j]), 1.0f)));
      s.bone_points.push_back(
          glm::vec3(world * glm::vec4(translation_of(s.model[static_cast<std::size_t>(parents[j])]), 1.0f)));
    }
    if (Status drawn = s.bones->draw(s.frame->frame_target(), camera, s.bone_points, bone_colour); !drawn)
      return drawn;
  }
  return s.frame->show_in(view);
}

std::uint32_t StudioScene::coat_texture() const {
  const render::TargetHandle shown = state_->shown_coat();
  return shown ? state_->resources->get(shown)->texture : 0;
}

std::uint32_t StudioScene::mask_texture() const {
  return state_->mask ? state_->resources->get(state_->mask)->texture : 0;
}

int StudioScene::walk_frames() const { return state_->baked.num_frames(); }

double StudioScene::frames_per_second() const { return state_->frames_per_second; }

const VaryModel& StudioScene::source() const { return state_->source; }

Status StudioScene::export_horse(const std::filesystem::path& folder) const {
  const State& s = *state_;
  if (!s.shown_coat()) return Error{"export: no coat made yet"};
  Result<anim::Image> coat = read_horse_coat(s.source, s.resources->get(s.shown_coat())->texture);
  if (!coat) return Error{"export: coat: " + coat.error().message};
  Result<HorseShape> shape = shape_horse(s.source.skeleton, s.modifier, s.source.gait, &s.source.walk);
  if (!shape) return Error{"export: " + shape.error().message};
  return write_horse_files(s.source, *shape, std::move(*coat), folder, "horse");
}

}  // namespace herd::scenes
