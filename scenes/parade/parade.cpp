#include "parade.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "coat_memory.hpp"
#include "frame_image.hpp"
#include "herd/anim/coat_atlas.hpp"
#include "herd/anim/gait.hpp"
#include "herd/anim/levels.hpp"
#include "herd/anim/model_queries.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/crowd_renderer.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/render/window.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/render_system.hpp"
#include "herd/systems/scene_config.hpp"
#include "herd/systems/simulation.hpp"
#include "orbit.hpp"
#include "parade_model.hpp"
#include "stage.hpp"

namespace herd::scenes {
namespace {

using Milliseconds = std::chrono::duration<double, std::milli>;

// The coat arrays' bytes, base layers included.
std::uint64_t array_bytes(const std::vector<CoatClassStats>& classes) {
  std::uint64_t bytes = 0;
  for (const CoatClassStats& c : classes) bytes += c.layers * c.layer_bytes;
  return bytes;
}

render::Camera view_camera(View view, const systems::SceneConfig& scene, int width, int height, float scale) {
  return view == View::field ? field_camera_for(scene, width, height, scale)
                             : camera_for(scene, width, height, scale);
}

// What a loaded model's walk needs from its own mesh: the ground under its feet and the stage's
// scale.
struct Walk {
  float ground = 0.0f;           // model units
  float stage_scale = 1.0f;      // model units per metre of the horse's stage
  float metres_per_unit = 1.0f;  // anim::metres_per_unit
};

Result<Walk> find_walk(const anim::Model& model, const anim::RawClip& raw, std::optional<glm::vec3> forward) {
  Result<anim::Skeleton> skeleton = anim::build_skeleton(model.skeleton);
  if (!skeleton) return skeleton.error();
  Result<anim::Clip> clip = anim::build_clip(raw, *skeleton);
  if (!clip) return clip.error();
  Result<anim::Gait> gait = anim::analyse_gait(model, *skeleton, *clip, {.forward = forward});
  if (!gait) return gait.error();
  const anim::Bounds bounds = anim::model_bounds(model);
  const glm::vec3 size = bounds.max - bounds.min;
  constexpr float horse_length = 2.5f;
  return Walk{gait->ground, std::clamp(std::max({size.x, size.y, size.z}) / horse_length, 0.01f, 1000.0f),
              anim::metres_per_unit(bounds)};
}

}  // namespace

struct Parade::State {
  render::Logger* logger = nullptr;
  ParadeOptions options;
  std::string model_name;
  std::string recipe_name;
  std::string clip_name;
  anim::WalkLock foot_lock;
  float stage_scale = 1.0f;  // the stage and the view in proportion to the model
  render::SteadyClock steady_clock;
  render::ManualClock manual_clock;
  render::Clock* clock = nullptr;
  double dt = 0.0;
  std::int64_t dt_micros = 0;
  double time_debt_micros = 0.0;  // fractional microseconds not yet given to the manual clock

  // GL objects, declared after the context so they are destroyed before it.
  std::unique_ptr<render::Context> context;
  render::Window* window = nullptr;
  std::unique_ptr<render::ResourceManager> resources;
  std::optional<render::TextureVariator> variator;
  std::optional<render::PreparedModel> prepared;
  std::optional<render::CrowdRenderer> renderer;
  std::optional<render::OffscreenTarget> target;
  std::optional<systems::Simulation> simulation;
  ecs::Registry registry;
  std::unique_ptr<systems::VariationSystem> variation;
  std::unique_ptr<systems::RenderSystem> render_system;

  render::Camera camera;
  render::Light light;
  Orbit orbit;                                // the window's mouse camera on top of `camera`
  std::optional<anim::RootBound> pose_bound;  // set: the simulation poses only the horses in view
  int camera_width = 0;
  int camera_height = 0;
  anim::Image last_frame;
  std::uint64_t frames = 0;
  std::uint64_t resource_bytes_peak = 0;
  FrameTimeHistogram total_ms;
  FrameTimeHistogram simulation_ms;
  FrameTimeHistogram variation_ms;
  FrameTimeHistogram render_ms;

  ~State() {
    // Everything below holds GL objects: the context must be current while they go.
    if (context) (void)context->make_current();
    render_system.reset();
    variation.reset();
    simulation.reset();
    target.reset();
    renderer.reset();
    prepared.reset();
    variator.reset();
    resources.reset();
  }
};

Parade::Parade(std::unique_ptr<State> state) : state_(std::move(state)) {}
Parade::~Parade() = default;

Result<std::unique_ptr<Parade>> Parade::create(const ParadeOptions& requested, render::Logger& logger) {
  auto state = std::make_unique<State>();
  State& s = *state;
  s.logger = &logger;
  s.options = requested;
  ParadeOptions& o = s.options;

  if (Status checked = check_parade_options(o); !checked) return checked.error();

  // The recipe, then the model: nothing is loaded for options that cannot work.
  Result<systems::Recipe> recipe =
      o.recipe.empty() ? systems::builtin_recipe() : systems::load_recipe(o.recipe);
  if (!recipe) return recipe.error();
  s.recipe_name = o.recipe.empty() ? std::string(systems::builtin_recipe_name) : o.recipe.string();
  Result<ParadeModel> loaded =
      load_parade_model(o.model, *recipe, o.clip, o.texture_size, o.foot_lock, logger);
  if (!loaded) return loaded.error();
  ParadeModel& m = *loaded;
  s.model_name = m.name;
  const anim::RawClip& walk = m.model.clips[m.walk];
  s.clip_name = walk.name;
  s.foot_lock = m.foot_lock;

  // A model of any size and unit walks on a stage and under a view in proportion to it, in its
  // own units (the built-in horse's, 2.5 m from nose to tail, is the measure; a recipe's bounds
  // stay in the model's units), its ground the lowest point of its feet.
  systems::WalkOptions walk_options{
      .speed = recipe->speed, .forward = recipe->forward, .ground = std::nullopt};
  if (!o.model.empty()) {
    Result<Walk> found = find_walk(m.model, walk, recipe->forward);
    if (!found) return m.error(found.error().message);
    walk_options.ground = found->ground;
    s.stage_scale = found->stage_scale;
    if (walk_options.speed) *walk_options.speed /= found->metres_per_unit;
    // A locked walk's feet are held to one speed: the herd walks at it.
    if (m.foot_lock.locked) walk_options.speed = m.foot_lock.speed;
  }
  // The simulation checks the skeleton, the clip and the scene.
  const systems::SceneConfig scene = o.view == View::field ? field_scene_for(o.horses, o.seed, s.stage_scale)
                                                           : scene_for(o.horses, o.seed, s.stage_scale);
  std::vector<std::string> mask_names;
  for (const anim::Image& mask : m.model.masks) mask_names.push_back(mask.name);
  systems::Recipe checked = *recipe;
  Result<systems::Simulation> simulation = systems::Simulation::create(
      m.model.skeleton, walk, scene, systems::recipe_roller(std::move(*recipe)), 130, walk_options);
  if (!simulation) return m.error(simulation.error().message);
  if (Status valid = systems::validate_recipe(checked, simulation->assets().skeleton, mask_names); !valid)
    return Error{valid.error().message + " (model " + s.model_name + ")"};

  // The coat arrays within the budget: size classes from the largest coat down, new coats at the
  // largest class that holds every horse.
  anim::Image& base_image = m.model.images[m.base_coat];
  Result<ParadeCoats> coats =
      plan_parade_coats(largest_coat_size(o.texture_size, base_image.width), o.horses, o.texture_budget,
                        o.coat_format, o.coat_classes ? systems::max_coat_classes : 1);
  if (!coats) return coats.error();
  o.texture_size = coats->plan.sizes.front();
  if (base_image.width != o.texture_size)
    base_image = anim::resize_image(base_image, o.texture_size, o.texture_size);
  // Levels of detail, which only the renderer draws (the coats are made on the full mesh).
  if (o.render && o.lod) anim::build_levels(m.model);
  const anim::Model& model = m.model;

  // The context: a window when asked or when a display exists, headless otherwise.
  if (o.display != DisplayMode::headless && o.render) {
    render::WindowConfig config;
    config.width = o.size.width;
    config.height = o.size.height;
    config.title = "herd parade";
    config.vsync = o.vsync;
    config.debug = o.debug_context;
    config.samples = o.samples;
    Result<std::unique_ptr<render::Window>> window = render::create_window(logger, config);
    if (window) {
      s.window = window->get();
      s.context = std::move(window).value();
      o.display = DisplayMode::window;
    } else if (o.display == DisplayMode::window) {
      return Error{"window: " + window.error().message};
    } else {
      logger.log(render::LogLevel::info, "no window (" + window.error().message + "): running headless");
    }
  }
  if (!s.context) {
    Result<std::unique_ptr<render::Context>> context =
        render::create_headless_context(logger, {.debug = o.debug_context, .prefer_device = true});
    if (!context) return context.error();
    s.context = std::move(context).value();
    o.display = DisplayMode::headless;
  }

  s.clock = o.simulated_clock ? static_cast<render::Clock*>(&s.manual_clock) : &s.steady_clock;
  s.dt = o.time_scale / o.frame_rate;
  s.resources = std::make_unique<render::ResourceManager>(*s.clock, logger);
  Result<render::TextureVariator> variator = render::TextureVariator::create(
      *s.resources, s.context->info(), {.mask_downscale = o.mask_scale, .coat_format = o.coat_format});
  if (!variator) return variator.error();
  s.variator.emplace(std::move(variator).value());
  Result<render::PreparedModel> prepared = s.variator->prepare(model);
  if (!prepared) return m.error(prepared.error().message);
  s.prepared.emplace(std::move(prepared).value());
  if (o.render) {
    const StageReach reach = stage_reach(scene, o.view == View::field, s.stage_scale);
    Result<render::CrowdRenderer> renderer =
        render::CrowdRenderer::create(model, logger,
                                      {.texture_slots = coats->first_slots,
                                       .texture_size = o.texture_size,
                                       .ground_size = reach.ground_size,
                                       .fade_distance = reach.fade_distance,
                                       .coat_format = o.coat_format,
                                       .more_coat_arrays = coats->more});
    if (!renderer) return m.error(renderer.error().message);
    s.renderer.emplace(std::move(renderer).value());
    Result<render::OffscreenTarget> target = render::OffscreenTarget::create(o.size.width, o.size.height, o.samples);
    if (!target) return target.error();
    s.target.emplace(std::move(target).value());
    s.render_system = std::make_unique<systems::RenderSystem>(*s.renderer, *s.resources);
    systems::LevelOfDetail detail =
        parade_level_of_detail(model, simulation->assets().skeleton, simulation->assets().clip, o.lod_error);
    detail.select = o.lod;
    detail.cull = o.cull;
    if (o.cull && o.cull_palettes) s.pose_bound = anim::RootBound{detail.bound_centre, detail.bound_radius};
    if (Status set = s.render_system->set_level_of_detail(std::move(detail)); !set) return set.error();
    if (o.coat_classes) {
      if (Status set = s.render_system->set_coat_classes({.default_size = coats->initial_size}); !set)
        return set.error();
    }
  }

  s.simulation.emplace(std::move(simulation).value());
  s.variation = std::make_unique<systems::VariationSystem>(*s.variator, *s.prepared, *s.resources, *s.clock,
                                                           logger, coats->initial_size,
                                                           s.simulation->roller(), o.budget, o.variations);
  s.simulation->spawn(s.registry, static_cast<std::size_t>(o.horses));
  s.camera = view_camera(o.view, scene, o.size.width, o.size.height, s.stage_scale);
  if (o.render && o.variations && o.coat_classes) {
    // The first coats at the sizes their horses are drawn at: the herd posed where it stands (a
    // step of no time) and the classes chosen as the first frame will.
    if (Status posed = s.simulation->step(s.registry, 0.0f); !posed) return posed.error();
    if (Status chosen =
            s.render_system->choose_coat_sizes(s.registry, s.simulation->palettes(), s.camera, o.size.height);
        !chosen)
      return chosen.error();
  }
  if (o.warm_start && o.budget.max_per_frame > 0) {
    // Each update() runs at least one coat step while any horse is pending, so this ends.
    for (;;) {
      const systems::VariationFrameStats made = s.variation->update(s.registry, s.simulation->next_serial());
      if (made.pending == 0) break;
    }
  }
  s.camera_width = o.size.width;
  s.camera_height = o.size.height;
  return std::unique_ptr<Parade>(new Parade(std::move(state)));
}

Result<FrameTimings> Parade::step() {
  State& s = *state_;
  FrameTimings timings;
  const auto start = std::chrono::steady_clock::now();
  // Another parade (or context) may have been made current since the last frame.
  if (Status current = s.context->make_current(); !current) return current.error();
  if (s.options.simulated_clock) {
    // Whole microseconds, the remainder carried, so simulated time never drifts.
    s.time_debt_micros += s.dt * 1e6;
    const auto whole = static_cast<std::int64_t>(std::floor(s.time_debt_micros));
    s.time_debt_micros -= static_cast<double>(whole);
    s.manual_clock.advance(render::Microseconds{whole});
  }

  // The frame's camera, known before the step so that the simulation poses only what it sees.
  const glm::vec3 centre = stage_centre(s.simulation->scene());
  const auto steered = [&](const render::Camera& base) {
    return orbit_camera(base, orbit_pivot(base, centre), s.orbit);
  };
  render::Camera shown = s.camera;
  int width = 0;
  int height = 0;
  bool one_view = true;  // everything drawn this frame is seen through `shown`
  if (s.options.render && s.window != nullptr) {
    s.window->poll_events();
    width = s.window->framebuffer_width();
    height = s.window->framebuffer_height();
    if (width > 0 && height > 0 && (width != s.camera_width || height != s.camera_height)) {
      s.camera = view_camera(s.options.view, s.simulation->scene(), width, height, s.stage_scale);
      s.camera_width = width;
      s.camera_height = height;
    }
    s.orbit = steer(s.orbit, s.window->take_view_input(), height);
    shown = steered(s.camera);
    // A saved frame of the requested size has a camera of its own.
    one_view = !s.options.capture;
  }
  std::optional<systems::PoseCulling> culling;
  if (s.pose_bound && one_view) culling = systems::PoseCulling{shown.projection * shown.view, *s.pose_bound};
  s.simulation->set_pose_culling(culling);

  const std::uint64_t recycled_before = s.simulation->recycled();
  if (Status stepped = s.simulation->step(s.registry, static_cast<float>(s.dt)); !stepped)
    s.logger->log(render::LogLevel::warning, "parade: " + stepped.error().message);
  timings.recycled = s.simulation->recycled() - recycled_before;
  const auto simulated = std::chrono::steady_clock::now();

  timings.variation = s.variation->update(s.registry, s.simulation->next_serial());
  const auto varied = std::chrono::steady_clock::now();

  Status frame = Ok{};
  if (s.options.render) {
    const std::span<const std::uint8_t> unposed = s.simulation->unposed();
    if (s.window != nullptr) {
      if (width > 0 && height > 0) {
        frame = s.render_system->draw(s.registry, s.simulation->palettes(),
                                      render::FrameTarget{0, width, height}, shown, s.light, unposed);
      }
      if (frame && s.options.capture) {
        // The saved frame has the requested size, whatever the window's is.
        const render::Camera camera = view_camera(s.options.view, s.simulation->scene(), s.target->width(),
                                                  s.target->height(), s.stage_scale);
        frame = s.render_system->draw(s.registry, s.simulation->palettes(), s.target->frame_target(),
                                      steered(camera), s.light, unposed);
      }
    } else {
      frame = s.render_system->draw(s.registry, s.simulation->palettes(), s.target->frame_target(), shown,
                                    s.light, unposed);
    }
    timings.select_ms = s.render_system->stats().select_ms;
    timings.submit_ms = s.render_system->stats().submit_ms;
    // The GPU's work on the frame apart from reading it back.
    const auto finishing = std::chrono::steady_clock::now();
    render::gl::finish();
    const auto finished = std::chrono::steady_clock::now();
    timings.finish_ms = Milliseconds(finished - finishing).count();
    if (frame && s.options.capture) {
      Result<anim::Image> image = s.target->read();
      timings.readback_ms = Milliseconds(std::chrono::steady_clock::now() - finished).count();
      if (image) {
        s.last_frame = std::move(image).value();
      } else {
        frame = image.error();
      }
    }
    if (s.window != nullptr) s.window->swap_buffers();
  }
  // Expiry also happens on frames that acquire nothing.
  s.resources->update();
  if (s.frames == 0 && s.options.warm_start && s.options.render) {
    // The warm start made a whole herd's coats at once and this first draw adopted them: their
    // targets are idle now, many more than one coat at a time needs. Give the burst back, so the
    // pool starts from its steady working set instead of shedding the surplus over seconds.
    s.resources->trim();
  }
  const auto end = std::chrono::steady_clock::now();

  timings.simulation_ms = Milliseconds(simulated - start).count();
  timings.palettes_ms = s.simulation->palettes_ms();
  timings.variation_ms = Milliseconds(varied - simulated).count();
  timings.render_ms = Milliseconds(end - varied).count();
  timings.total_ms = Milliseconds(end - start).count();
  s.total_ms.add(timings.total_ms);
  s.simulation_ms.add(timings.simulation_ms);
  s.variation_ms.add(timings.variation_ms);
  s.render_ms.add(timings.render_ms);
  ++s.frames;
  s.resource_bytes_peak = std::max(s.resource_bytes_peak, s.resources->stats().live_bytes);
  if (!frame) return Error{"parade: frame " + std::to_string(s.frames) + ": " + frame.error().message};
  return timings;
}

bool Parade::should_close() const { return state_->window != nullptr && state_->window->should_close(); }
const ParadeOptions& Parade::options() const { return state_->options; }
const std::string& Parade::model_name() const { return state_->model_name; }
const std::string& Parade::clip_name() const { return state_->clip_name; }
const anim::WalkLock& Parade::foot_lock() const { return state_->foot_lock; }
const std::string& Parade::recipe_name() const { return state_->recipe_name; }
const render::ContextInfo& Parade::context_info() const { return state_->context->info(); }
const render::ResourceStats& Parade::resource_stats() const { return state_->resources->stats(); }
const anim::Image& Parade::last_frame() const { return state_->last_frame; }

ParadeCounters Parade::counters() const {
  const State& s = *state_;
  ParadeCounters c;
  c.frames = s.frames;
  c.recycles = s.simulation->recycled();
  const systems::VariationTotals& totals = s.variation->totals();
  c.variations_generated = totals.generated + totals.pregenerated;
  c.generated = totals.generated;
  c.pregenerated = totals.pregenerated;
  s.registry.view<systems::VariationComponent>().each([&c](auto, const systems::VariationComponent& v) {
    if (v.state == systems::ComponentState::pending) ++c.pending;
  });
  c.lookahead_hits = totals.lookahead_hits;
  c.failed = totals.failed;
  c.layer_copies = s.render_system ? s.render_system->stats().copies : 0;
  c.filter_programs = s.variator ? s.variator->filter_programs() : 0;
  return c;
}

std::vector<CoatClassStats> Parade::coat_classes() const {
  std::vector<CoatClassStats> classes;
  const render::CrowdRenderer* renderer = state_->renderer ? &*state_->renderer : nullptr;
  if (renderer == nullptr) return classes;
  const std::vector<std::size_t>& in_use = state_->render_system->stats().coats_per_array;
  for (int a = 0; a < renderer->array_count(); ++a) {
    const int size = renderer->texture_size(a);
    if (classes.empty() || classes.back().size != size)
      classes.push_back({size, 0, 0, 0, renderer->layer_bytes(a)});
    CoatClassStats& c = classes.back();
    c.layers += static_cast<std::uint64_t>(renderer->layer_count(a));
    c.capacity += static_cast<std::uint64_t>(renderer->layer_count(a) - 1);
    if (static_cast<std::size_t>(a) < in_use.size()) c.coats += in_use[static_cast<std::size_t>(a)];
  }
  return classes;
}

int Parade::texture_layers() const {
  int layers = 0;
  for (const CoatClassStats& c : coat_classes()) layers += static_cast<int>(c.layers);
  return layers;
}

std::uint64_t Parade::texture_array_bytes() const { return array_bytes(coat_classes()); }

ParadeStats Parade::stats() const {
  const State& s = *state_;
  ParadeStats stats;
  stats.frames = s.frames;
  stats.frame_ms_median = s.total_ms.quantile(0.5);
  stats.frame_ms_p99 = s.total_ms.quantile(0.99);
  stats.frame_ms_mean = s.total_ms.mean();
  stats.frame_ms_max = s.total_ms.max();
  stats.simulation_ms_median = s.simulation_ms.quantile(0.5);
  stats.variation_ms_median = s.variation_ms.quantile(0.5);
  stats.render_ms_median = s.render_ms.quantile(0.5);
  stats.counters = counters();
  stats.coat_classes = coat_classes();
  stats.texture_array_bytes = array_bytes(stats.coat_classes);
  stats.resources = s.resources->stats();
  stats.resource_bytes = stats.resources.live_bytes;
  stats.texture_bytes = stats.texture_array_bytes + stats.resource_bytes;
  stats.resource_bytes_peak = std::max(s.resource_bytes_peak, stats.resource_bytes);
  if (s.render_system) {
    stats.culled = s.render_system->stats().culled;
    const std::span<const std::uint8_t> unposed = s.simulation->unposed();
    stats.unposed = static_cast<std::size_t>(std::count(unposed.begin(), unposed.end(), std::uint8_t{1}));
    stats.drawn_per_level = s.render_system->stats().drawn_per_level;
    stats.coat_class_changes = s.render_system->stats().coat_class_changes;
  }
  return stats;
}

}  // namespace herd::scenes
