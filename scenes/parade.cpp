#include "parade.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/model_queries.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/crowd_renderer.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/render/window.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/render_system.hpp"
#include "herd/systems/scene_config.hpp"
#include "herd/systems/simulation.hpp"

namespace herd::scenes {

std::string_view to_string(DisplayMode mode) {
  switch (mode) {
    case DisplayMode::automatic:
      return "auto";
    case DisplayMode::headless:
      return "headless";
    case DisplayMode::window:
      return "window";
  }
  return "auto";
}

Result<FrameSize> parse_frame_size(std::string_view text) {
  const auto bad = [&] { return Error{"size '" + std::string(text) + "': expected WxH, e.g. 1280x720"}; };
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string_view::npos || x == 0 || x + 1 == text.size()) return bad();
  FrameSize size;
  const char* begin = text.data();
  const char* mid = begin + x;
  const char* end = begin + text.size();
  auto [w_end, w_error] = std::from_chars(begin, mid, size.width);
  auto [h_end, h_error] = std::from_chars(mid + 1, end, size.height);
  if (w_error != std::errc{} || w_end != mid || h_error != std::errc{} || h_end != end) return bad();
  return size;
}

Status check_frame_size(FrameSize size) {
  const std::string what = "size " + std::to_string(size.width) + "x" + std::to_string(size.height);
  if (size.width < 1 || size.height < 1 || size.width > max_frame_edge || size.height > max_frame_edge) {
    return Error{what + ": each side must be 1 to " + std::to_string(max_frame_edge)};
  }
  if (std::int64_t{size.width} * size.height > max_frame_pixels) {
    return Error{what + ": more than the limit of " + std::to_string(max_frame_pixels) + " pixels (8192x8192)"};
  }
  return Ok{};
}

// --- FrameTimeHistogram ---------------------------------------------------------------------

void FrameTimeHistogram::add(double milliseconds) {
  if (!std::isfinite(milliseconds) || milliseconds < 0.0) milliseconds = 0.0;
  std::size_t bucket = 0;
  if (milliseconds > lowest) {
    const double index = std::floor(std::log(milliseconds / lowest) / std::log(ratio)) + 1.0;
    bucket = static_cast<std::size_t>(std::min(index, static_cast<double>(buckets - 1)));
  }
  ++counts_[bucket];
  min_ = count_ == 0 ? milliseconds : std::min(min_, milliseconds);
  max_ = count_ == 0 ? milliseconds : std::max(max_, milliseconds);
  ++count_;
  sum_ += milliseconds;
}

double FrameTimeHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  if (q >= 1.0) return max_;
  // Nearest rank: the smallest value with at least q·count values at or below it.
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < buckets; ++b) {
    seen += counts_[b];
    if (seen >= rank) {
      if (b == 0) return min_;
      // Bucket b holds (lowest·ratio^(b-1), lowest·ratio^b]; its geometric midpoint, kept
      // within the exact extremes.
      const double mid = lowest * std::pow(ratio, static_cast<double>(b) - 0.5);
      return std::clamp(mid, min_, max_);
    }
  }
  return max_;
}

// --- helpers --------------------------------------------------------------------------------

std::uint64_t frame_hash(const anim::Image& image) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  const auto mix = [&hash](std::uint8_t byte) {
    hash ^= byte;
    hash *= 0x100000001b3ull;
  };
  for (const int value : {image.width, image.height, image.channels}) {
    for (int shift = 0; shift < 32; shift += 8) mix(static_cast<std::uint8_t>(static_cast<unsigned>(value) >> shift));
  }
  for (const std::uint8_t byte : image.pixels) mix(byte);
  return hash;
}

anim::Image resize_square(const anim::Image& image, int size) {
  anim::Image out{image.name, size, size, image.channels, {}};
  const int channels = image.channels;
  out.pixels.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * static_cast<std::size_t>(channels));
  if (image.width <= 0 || image.height <= 0 || channels <= 0) return out;
  const auto texel = [&](int x, int y, int c) {
    x = std::clamp(x, 0, image.width - 1);
    y = std::clamp(y, 0, image.height - 1);
    return static_cast<double>(
        image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) *
                         static_cast<std::size_t>(channels) +
                     static_cast<std::size_t>(c)]);
  };
  const double sx = static_cast<double>(image.width) / size;
  const double sy = static_cast<double>(image.height) / size;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      for (int c = 0; c < channels; ++c) {
        double value = 0.0;
        if (sx >= 1.0 && sy >= 1.0) {
          // Shrinking: the mean of the source texels whose centres fall in this texel's footprint.
          const int x0 = static_cast<int>(std::floor(x * sx));
          const int x1 = std::max(x0 + 1, static_cast<int>(std::floor((x + 1) * sx)));
          const int y0 = static_cast<int>(std::floor(y * sy));
          const int y1 = std::max(y0 + 1, static_cast<int>(std::floor((y + 1) * sy)));
          double sum = 0.0;
          for (int v = y0; v < y1; ++v) {
            for (int u = x0; u < x1; ++u) sum += texel(u, v, c);
          }
          value = sum / static_cast<double>((x1 - x0) * (y1 - y0));
        } else {
          const double u = (x + 0.5) * sx - 0.5;
          const double v = (y + 0.5) * sy - 0.5;
          const int u0 = static_cast<int>(std::floor(u));
          const int v0 = static_cast<int>(std::floor(v));
          const double fu = u - u0;
          const double fv = v - v0;
          value = (texel(u0, v0, c) * (1 - fu) + texel(u0 + 1, v0, c) * fu) * (1 - fv) +
                  (texel(u0, v0 + 1, c) * (1 - fu) + texel(u0 + 1, v0 + 1, c) * fu) * fv;
        }
        out.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x)) *
                       static_cast<std::size_t>(channels) +
                   static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0l, 255l));
      }
    }
  }
  return out;
}

std::uint64_t mipmapped_rgba8_bytes(int size) {
  std::uint64_t bytes = 0;
  for (std::uint64_t edge = static_cast<std::uint64_t>(std::max(size, 1));; edge = std::max<std::uint64_t>(1, edge / 2)) {
    bytes += edge * edge * 4;
    if (edge == 1) break;
  }
  return bytes;
}

namespace {

using Milliseconds = std::chrono::duration<double, std::milli>;

constexpr int max_horses = max_parade_horses;
// GL 4.5 guarantees at least 2048 array layers; one is the base coat.
constexpr int max_texture_slots = 2047;
constexpr int auto_texture_size = 1024;
constexpr int min_auto_texture_size = 64;

[[maybe_unused]] bool power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

std::string describe_bytes(std::uint64_t bytes) {
  const double mib = static_cast<double>(bytes) / (1024.0 * 1024.0);
  char text[32];
  std::snprintf(text, sizeof text, "%.0f MiB", mib);
  return text;
}

// The stage for `horses` horses: three lanes for the parade's nine, more lanes and longer lanes
// for bigger crowds so each lane keeps about 4 m between horses.
systems::SceneConfig scene_for(int horses, std::uint64_t seed) {
  systems::SceneConfig scene;
  scene.seed = seed;
  const double lanes = std::max(3.0, std::round(std::sqrt(horses / 3.0)));
  scene.lanes = static_cast<std::uint32_t>(lanes);
  const double per_lane = std::ceil(horses / lanes);
  const float half = static_cast<float>(std::max(12.0, per_lane * 4.0 * 0.5));
  scene.start_z = -half;
  scene.end_z = half;
  scene.lane_width = 3.0f;
  scene.spacing = 3.0f;
  return scene;
}

// The side view: the middle lane centred, about two thirds of the lane length across the screen
// (entering and leaving happen off screen), the eye raised so the far lanes show above the near
// ones.
render::Camera camera_for(const systems::SceneConfig& scene, int width, int height) {
  render::SideCameraConfig config;
  const float length = scene.end_z - scene.start_z;
  const float depth = static_cast<float>(scene.lanes - 1) * scene.lane_width;
  config.scene_width = std::max(8.0f, 0.62f * length);
  config.lane_centre = {0.0f, 0.0f, 0.0f};
  config.look_height = 0.8f + 0.05f * depth;
  config.eye_height = 2.4f + 0.3f * depth;
  config.aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
  config.far_plane = std::max(400.0f, 4.0f * length);
  return render::side_camera(config);
}

}  // namespace

// --- Parade ---------------------------------------------------------------------------------

struct Parade::State {
  render::Logger* logger = nullptr;
  ParadeOptions options;
  std::string model_name;
  std::string recipe_name;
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

  // Plain options first: nothing is loaded for a command line that cannot work.
  if (o.horses < 1 || o.horses > max_horses)
    return Error{"horses: " + std::to_string(o.horses) + ": expected 1 to " + std::to_string(max_horses)};
  if (Status size = check_frame_size(o.size); !size) return size.error();
  // The command line checked the texture size (cli::texture_size); within GL 4.5's limits.
  assert((o.texture_size == 0 ||
          (power_of_two(o.texture_size) && o.texture_size >= 16 && o.texture_size <= 4096)) &&
         "ParadeOptions::texture_size: 0 or a power of two from 16 to 4096");
  if (o.mask_scale != 1 && o.mask_scale != 2 && o.mask_scale != 4)
    return Error{"mask scale " + std::to_string(o.mask_scale) + ": expected 1, 2 or 4"};
  if (!std::isfinite(o.time_scale) || !(o.time_scale > 0.0) || o.time_scale > 1000.0)
    return Error{"time scale: expected a number above 0, at most 1000"};
  if (!std::isfinite(o.frame_rate) || !(o.frame_rate >= 1.0) || o.frame_rate > 1000.0)
    return Error{"frame rate: expected 1 to 1000"};
  if (o.budget.max_per_frame < 0 || o.budget.lookahead < 0 || o.budget.steps_per_frame < 0 ||
      !(o.budget.milliseconds >= 0.0))
    return Error{"variation budget: max_per_frame, steps_per_frame, lookahead and milliseconds must not be negative"};

  // The recipe.
  Result<systems::Recipe> recipe =
      o.recipe.empty() ? systems::builtin_recipe() : systems::load_recipe(o.recipe);
  if (!recipe) return recipe.error();
  s.recipe_name = o.recipe.empty() ? std::string(systems::builtin_recipe_name) : o.recipe.string();

  // The model.
  anim::Model model;
  if (o.model.empty()) {
    model = anim::build_horse();
    s.model_name = "built-in horse";
  } else {
    s.model_name = o.model.string();
    std::vector<std::string> warnings;
    Result<anim::Model> loaded = anim::load_gltf(o.model, &warnings);
    if (!loaded) return loaded.error();
    model = std::move(loaded).value();
    for (const std::string& warning : warnings) logger.log(render::LogLevel::warning, warning);
  }
  const auto model_error = [&](const std::string& message) {
    // Most messages below come from parts that do not know the file; name it once, in place of
    // the "model: " of the parts that say only that much.
    if (message.find(s.model_name) != std::string::npos) return Error{message};
    constexpr std::string_view prefix = "model: ";
    if (message.starts_with(prefix)) return Error{s.model_name + ": " + message.substr(prefix.size())};
    return Error{s.model_name + ": " + message};
  };
  const int flat_size = o.texture_size > 0 ? o.texture_size : auto_texture_size;
  if (Status ready = systems::prepare_model_for_recipe(*recipe, model, flat_size); !ready) {
    // The recipe's mask files are named by the recipe; the model's own faults by the model.
    if (!ready.error().message.starts_with("model: ")) return ready.error();
    return model_error(ready.error().message);
  }
  Result<std::size_t> base = anim::base_coat_index(model);
  if (!base) return model_error(base.error().message);
  Result<anim::Image> base_coat =
      anim::base_coat_image(model, o.texture_size > 0 ? o.texture_size : auto_texture_size);
  if (!base_coat) return model_error(base_coat.error().message);
  const anim::Image& base_image = *base_coat;
  if (base_image.width <= 0 || base_image.width != base_image.height)
    return model_error("images: base colour texture " + std::to_string(base_image.width) + "x" +
                       std::to_string(base_image.height) + " is not square");
  Result<std::size_t> walk_index = anim::walk_clip(model);
  if (!walk_index) return model_error(walk_index.error().message);
  const anim::RawClip* walk = &model.clips[*walk_index];

  // The simulation checks the skeleton, the clip and the scene.
  const systems::SceneConfig scene = scene_for(o.horses, o.seed);
  std::vector<std::string> mask_names;
  for (const anim::Image& mask : model.masks) mask_names.push_back(mask.name);
  systems::Recipe checked = *recipe;
  Result<systems::Simulation> simulation =
      systems::Simulation::create(model.skeleton, *walk, scene, systems::recipe_roller(std::move(*recipe)));
  if (!simulation) return model_error(simulation.error().message);
  if (Status valid = systems::validate_recipe(checked, simulation->assets().skeleton, mask_names); !valid)
    return Error{valid.error().message + " (model " + s.model_name + ")"};

  // Texture size and the array's memory.
  const int slots = std::min(o.horses, max_texture_slots);
  const auto array_bytes = [&](int size) {
    return static_cast<std::uint64_t>(slots + 1) * mipmapped_rgba8_bytes(size);
  };
  if (o.texture_size == 0) {
    int size = auto_texture_size;
    while (size > base_image.width && size > min_auto_texture_size) size /= 2;
    while (size > min_auto_texture_size && array_bytes(size) > o.texture_memory) size /= 2;
    o.texture_size = size;
  }
  if (array_bytes(o.texture_size) > o.texture_memory) {
    return Error{"texture size " + std::to_string(o.texture_size) + ": " + std::to_string(slots + 1) +
                 " layers need " + describe_bytes(array_bytes(o.texture_size)) + ", more than the " +
                 describe_bytes(o.texture_memory) + " texture memory allowed (choose a smaller texture size)"};
  }
  if (base_image.width != o.texture_size) {
    model.images[*base] = resize_square(base_image, o.texture_size);
  }

  // The context: a window when asked or when a display exists, headless otherwise.
  if (o.display != DisplayMode::headless && o.render) {
    render::WindowConfig config;
    config.width = o.size.width;
    config.height = o.size.height;
    config.title = "herd parade";
    config.vsync = o.vsync;
    config.debug = o.debug_context;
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
  Result<render::TextureVariator> variator =
      render::TextureVariator::create(*s.resources, s.context->info(), {.mask_downscale = o.mask_scale});
  if (!variator) return variator.error();
  s.variator.emplace(std::move(variator).value());
  Result<render::PreparedModel> prepared = s.variator->prepare(model);
  if (!prepared) return model_error(prepared.error().message);
  s.prepared.emplace(std::move(prepared).value());
  if (o.render) {
    Result<render::CrowdRenderer> renderer =
        render::CrowdRenderer::create(model, logger, {.texture_slots = slots, .texture_size = o.texture_size});
    if (!renderer) return model_error(renderer.error().message);
    s.renderer.emplace(std::move(renderer).value());
    Result<render::OffscreenTarget> target = render::OffscreenTarget::create(o.size.width, o.size.height);
    if (!target) return target.error();
    s.target.emplace(std::move(target).value());
    s.render_system = std::make_unique<systems::RenderSystem>(*s.renderer, *s.resources);
  }

  s.simulation.emplace(std::move(simulation).value());
  s.variation = std::make_unique<systems::VariationSystem>(*s.variator, *s.prepared, *s.resources, *s.clock,
                                                           logger, o.texture_size, s.simulation->roller(),
                                                           o.budget, o.variations);
  s.simulation->spawn(s.registry, static_cast<std::size_t>(o.horses));
  if (o.warm_start && o.budget.max_per_frame > 0) {
    // Each update() runs at least one coat step while any horse is pending, so this ends.
    for (;;) {
      const systems::VariationFrameStats made = s.variation->update(s.registry, s.simulation->next_serial());
      if (made.pending == 0) break;
    }
  }
  s.camera = camera_for(scene, o.size.width, o.size.height);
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

  const std::uint64_t recycled_before = s.simulation->recycled();
  if (Status stepped = s.simulation->step(s.registry, static_cast<float>(s.dt)); !stepped)
    s.logger->log(render::LogLevel::warning, "parade: " + stepped.error().message);
  timings.recycled = s.simulation->recycled() - recycled_before;
  const auto simulated = std::chrono::steady_clock::now();

  timings.variation = s.variation->update(s.registry, s.simulation->next_serial());
  const auto varied = std::chrono::steady_clock::now();

  Status frame = Ok{};
  if (s.options.render) {
    if (s.window != nullptr) {
      s.window->poll_events();
      const int width = s.window->framebuffer_width();
      const int height = s.window->framebuffer_height();
      if (width > 0 && height > 0) {
        if (width != s.camera_width || height != s.camera_height) {
          s.camera = camera_for(s.simulation->scene(), width, height);
          s.camera_width = width;
          s.camera_height = height;
        }
        frame = s.render_system->draw(s.registry, s.simulation->palettes(), render::FrameTarget{0, width, height},
                                      s.camera, s.light);
      }
      if (frame && s.options.capture) {
        // The saved frame has the requested size, whatever the window's is.
        const render::Camera camera = camera_for(s.simulation->scene(), s.target->width(), s.target->height());
        frame = s.render_system->draw(s.registry, s.simulation->palettes(), s.target->frame_target(), camera,
                                      s.light);
      }
    } else {
      frame = s.render_system->draw(s.registry, s.simulation->palettes(), s.target->frame_target(), s.camera,
                                    s.light);
    }
    if (frame && s.options.capture) {
      Result<anim::Image> image = s.target->read();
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

int Parade::texture_layers() const { return state_->renderer ? state_->renderer->layer_count() : 0; }

std::uint64_t Parade::texture_array_bytes() const {
  if (!state_->renderer) return 0;
  return static_cast<std::uint64_t>(state_->renderer->layer_count()) *
         mipmapped_rgba8_bytes(state_->renderer->texture_size());
}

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
  stats.texture_array_bytes = texture_array_bytes();
  stats.resources = s.resources->stats();
  stats.resource_bytes = stats.resources.live_bytes;
  stats.texture_bytes = stats.texture_array_bytes + stats.resource_bytes;
  stats.resource_bytes_peak = std::max(s.resource_bytes_peak, stats.resource_bytes);
  return stats;
}

std::string parade_report_json(const Parade& parade, int indent) {
  const ParadeStats stats = parade.stats();
  const ParadeOptions& o = parade.options();
  const render::ContextInfo& info = parade.context_info();
  const render::ResourceStats& r = stats.resources;
  const auto category = [](const render::CategoryStats& c) {
    return nlohmann::json{{"targets", c.targets}, {"bytes", c.bytes}};
  };
  nlohmann::json report;
  report["frames"] = stats.frames;
  report["frame_ms"] = {{"median", stats.frame_ms_median},
                        {"p99", stats.frame_ms_p99},
                        {"mean", stats.frame_ms_mean},
                        {"max", stats.frame_ms_max},
                        {"p99_over_median",
                         stats.frame_ms_median > 0.0 ? stats.frame_ms_p99 / stats.frame_ms_median : 0.0},
                        {"simulation_median", stats.simulation_ms_median},
                        {"variation_median", stats.variation_ms_median},
                        {"render_median", stats.render_ms_median}};
  report["variations_generated"] = stats.counters.variations_generated;
  report["lookahead_hits"] = stats.counters.lookahead_hits;
  report["variations_failed"] = stats.counters.failed;
  report["recycles"] = stats.counters.recycles;
  report["layer_copies"] = stats.counters.layer_copies;
  report["texture_memory"] = {{"texture_size", o.texture_size},
                              {"layers", parade.texture_layers()},
                              {"array_bytes", stats.texture_array_bytes},
                              {"resource_bytes", stats.resource_bytes},
                              {"resource_bytes_peak", stats.resource_bytes_peak},
                              {"total_bytes", stats.texture_bytes}};
  report["resources"] = {{"assigned", category(r.assigned)},
                         {"intermediate", category(r.intermediate)},
                         {"idle", category(r.idle)},
                         {"free_stack", category(r.free_stack)},
                         {"live_textures", r.live_textures},
                         {"live_framebuffers", r.live_framebuffers},
                         {"hits", r.hits},
                         {"misses", r.misses},
                         {"expired", r.expired},
                         {"deleted", r.deleted}};
  report["options"] = {{"display", std::string(to_string(o.display))},
                       {"horses", o.horses},
                       {"seed", o.seed},
                       {"frames", o.frames},
                       {"out", o.out.string()},
                       {"model", parade.model_name()},
                       {"recipe", parade.recipe_name()},
                       {"size", std::to_string(o.size.width) + "x" + std::to_string(o.size.height)},
                       {"texture_size", o.texture_size},
                       {"mask_scale", o.mask_scale},
                       {"variations", o.variations},
                       {"time_scale", o.time_scale},
                       {"frame_rate", o.frame_rate},
                       {"simulated_clock", o.simulated_clock},
                       {"budget",
                        {{"max_per_frame", o.budget.max_per_frame},
                         {"milliseconds", o.budget.milliseconds},
                         {"steps_per_frame", o.budget.steps_per_frame},
                         {"lookahead", o.budget.lookahead}}}};
  report["renderer"] = {{"platform", std::string(render::to_string(info.platform))},
                        {"vendor", info.vendor},
                        {"renderer", info.renderer},
                        {"version", info.version}};
  if (!parade.last_frame().pixels.empty()) {
    char hash[20];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(frame_hash(parade.last_frame())));
    report["last_frame_hash"] = hash;
  }
  return report.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace herd::scenes
