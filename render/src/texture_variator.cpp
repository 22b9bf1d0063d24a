#include "herd/render/texture_variator.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include <epoxy/gl.h>

#include "herd/render/image_io.hpp"
#include "herd/render/noise.hpp"
#include "pass_gl.hpp"

namespace herd::render {
namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

Status check_procedural(const ProceduralTexture& t, const std::string& where) {
  if (!finite(t.frequency)) return Error{where + ": frequency: not finite"};
  if (!finite(t.displacement)) return Error{where + ": displacement: not finite"};
  if (!std::isfinite(t.threshold)) return Error{where + ": threshold: not finite"};
  if (!std::isfinite(t.sharpness)) return Error{where + ": sharpness: not finite"};
  if (!std::isfinite(t.distortion)) return Error{where + ": distortion: not finite"};
  if (!std::isfinite(t.bounds_falloff) || t.bounds_falloff < 0.0f) {
    return Error{where + ": bounds_falloff: must be finite and not negative"};
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (std::isnan(t.bounds_min[axis]) || std::isnan(t.bounds_max[axis]) || t.bounds_min[axis] > t.bounds_max[axis]) {
      return Error{where + ": bounds: min " + "xyz"[axis] + " is above max " + "xyz"[axis]};
    }
  }
  return Ok{};
}

// Releases what it holds unless dismissed: nothing stays acquired when generate() fails.
class HeldTargets {
 public:
  explicit HeldTargets(ResourceManager& resources) : resources_(resources) {}
  HeldTargets(const HeldTargets&) = delete;
  HeldTargets& operator=(const HeldTargets&) = delete;
  ~HeldTargets() { release_all(); }
  void add(TargetHandle handle) { held_.push_back(handle); }
  /// Releases one held target now (it was consumed).
  void release(TargetHandle handle) {
    const auto it = std::find(held_.begin(), held_.end(), handle);
    if (it == held_.end()) return;
    resources_.release(handle);
    held_.erase(it);
  }
  /// Stops holding everything: the caller keeps the targets.
  void dismiss() { held_.clear(); }
  void release_all() {
    for (TargetHandle handle : held_) resources_.release(handle);
    held_.clear();
  }

 private:
  ResourceManager& resources_;
  std::vector<TargetHandle> held_;
};

// Accumulates per-pass wall time, waiting for the GPU at the start of a step and at each mark
// when timing (a job's steps may lie frames apart: only the time inside a step counts).
class PassClock {
 public:
  PassClock(VariationStats* stats, bool timed) : stats_(stats), timed_(timed && stats != nullptr) {}
  void start() {
    if (!timed_) return;
    glFinish();
    last_ = std::chrono::steady_clock::now();
  }
  void mark(VariationPass pass, int draws = 1) {
    if (stats_ == nullptr) return;
    stats_->draws[static_cast<int>(pass)] += draws;
    if (!timed_) return;
    glFinish();
    const auto now = std::chrono::steady_clock::now();
    stats_->milliseconds[static_cast<int>(pass)] += std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
  }

 private:
  VariationStats* stats_;
  bool timed_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

std::string_view to_string(VariationPass pass) {
  switch (pass) {
    case VariationPass::procedural: return "procedural";
    case VariationPass::blend: return "blend";
    case VariationPass::filter: return "filter";
    case VariationPass::dilation: return "dilation";
    case VariationPass::mipmaps: return "mipmaps";
  }
  return "?";
}

std::size_t PreparedModel::mask_index(std::string_view name) const {
  std::size_t at = 0;
  while (at < masks_.size() && masks_[at].first != name) ++at;
  return at;
}

std::uint32_t PreparedModel::mask_texture(std::string_view name) const {
  const std::size_t at = mask_index(name);
  return at < masks_.size() ? masks_[at].second.id() : 0;
}

std::vector<std::string> PreparedModel::mask_names() const {
  std::vector<std::string> names;
  for (const auto& mask : masks_) names.push_back(mask.first);
  return names;
}

Result<TextureVariator> TextureVariator::create(ResourceManager& resources, const ContextInfo& info,
                                                const VariatorConfig& config) {
  VariatorConfig filled = config;
  const int gl_units = info.max_texture_image_units;
  if (filled.texture_units == 0) filled.texture_units = gl_units;
  if (filled.texture_units > gl_units) {
    return Error{"texture variator: texture_units: " + std::to_string(filled.texture_units) +
                 " requested but the GPU has " + std::to_string(gl_units)};
  }
  if (filled.texture_units < 3) {
    return Error{"texture variator: texture_units: " + std::to_string(filled.texture_units) + " (needs at least 3)"};
  }
  if (filled.dilation_iterations == 0) filled.dilation_iterations = default_dilation_iterations;
  if (filled.dilation_iterations < 0) filled.dilation_iterations = 0;
  if (filled.mask_downscale == 0) filled.mask_downscale = 1;
  if (filled.filter_slices == 0) filled.filter_slices = default_filter_slices;
  if (filled.filter_slices < 1 || filled.filter_slices > 64) {
    return Error{"texture variator: filter_slices: " + std::to_string(filled.filter_slices) + " (must be 1 to 64)"};
  }
  if (filled.mask_downscale != 1 && filled.mask_downscale != 2 && filled.mask_downscale != 4) {
    return Error{"texture variator: mask_downscale: " + std::to_string(filled.mask_downscale) + " (must be 1, 2 or 4)"};
  }
  auto procedural = ProceduralPass::create();
  if (!procedural) return procedural.error();
  auto positions = PositionMapPass::create();
  if (!positions) return positions.error();
  auto blender = TextureBlender::create(gl_units, filled.texture_units);
  if (!blender) return blender.error();
  auto filter = ColourFilterPass::create(filled.texture_units);
  if (!filter) return filter.error();
  auto dilation = DilationPass::create();
  if (!dilation) return dilation.error();
  auto mipmaps = MipmapPass::create();
  if (!mipmaps) return mipmaps.error();
  return TextureVariator(resources, std::move(procedural).value(), std::move(positions).value(),
                         std::move(blender).value(),
                         std::move(filter).value(), std::move(dilation).value(), std::move(mipmaps).value(), filled,
                         info.max_texture_size);
}

Result<PreparedModel> TextureVariator::prepare(const anim::Model& model) const {
  auto data = collect_uv_mesh(model);
  if (!data) return data.error();

  int base_index = -1;
  for (const anim::Mesh& mesh : model.meshes) {
    for (const anim::Primitive& primitive : mesh.primitives) {
      if (base_index >= 0) break;
      if (primitive.material < 0 || primitive.material >= static_cast<int>(model.materials.size())) continue;
      const int texture = model.materials[static_cast<std::size_t>(primitive.material)].base_color_texture;
      if (texture >= 0 && texture < static_cast<int>(model.images.size())) base_index = texture;
    }
  }
  if (base_index < 0) return Error{"model: materials: no base-colour texture to vary"};
  const anim::Image& base_image = model.images[static_cast<std::size_t>(base_index)];

  PreparedModel prepared;
  prepared.cache_ = std::make_unique<PreparedModel::Cache>();
  prepared.cache_->resources = resources_;
  auto mesh = UvMesh::create(std::move(data).value());
  if (!mesh) return mesh.error();
  prepared.mesh_ = std::make_unique<UvMesh>(std::move(mesh).value());

  auto base = upload_texture(base_image, true);
  if (!base) return Error{"model: base texture '" + base_image.name + "': " + base.error().message};
  prepared.base_ = std::move(base).value();
  prepared.base_width_ = base_image.width;
  prepared.base_height_ = base_image.height;
  glTextureParameteri(prepared.base_.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(prepared.base_.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(prepared.base_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(prepared.base_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  for (const anim::Image& mask : model.masks) {
    if (mask.name.empty()) return Error{"model: masks: a mask has no name"};
    if (mask.channels != 1) {
      return Error{"model: mask '" + mask.name + "': channels: " + std::to_string(mask.channels) +
                   " (masks have one channel)"};
    }
    auto texture = upload_texture(mask, false);
    if (!texture) return Error{"model: mask '" + mask.name + "': " + texture.error().message};
    glTextureParameteri(texture->id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture->id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture->id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture->id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    prepared.masks_.emplace_back(mask.name, std::move(texture).value());
  }
  return prepared;
}

Result<const PreparedModel::SizeCache*> TextureVariator::size_cache(const PreparedModel& model, int size,
                                                                    bool dilation_map, bool mask_tiles,
                                                                    bool dilated) const {
  auto& sizes = model.cache_->sizes;
  const int key = 2 * size + (dilated ? 1 : 0);
  auto it = sizes.find(key);
  if (it == sizes.end()) {
    const TargetKey target_key{size, size, TextureFormat::rgba32f, false};
    auto target = resources_->acquire(target_key, PreparedModel::cache_owner);
    if (!target) return target.error();
    positions_.render(model.mesh(), *resources_->get(*target));
    if (dilated) {
      // Masks rendered smaller than the output are sampled bilinearly: positions extrapolated a
      // few texels past the charts keep the texels at a chart's edge from averaging in zeros.
      auto spare = resources_->acquire(target_key);
      if (!spare) {
        resources_->release(*target);
        return spare.error();
      }
      dilation_.run(*resources_->get(*target), *resources_->get(*spare), 2);
      resources_->release(*spare);
    }
    it = sizes.emplace(key, PreparedModel::SizeCache{*target, nullptr, nullptr, nullptr, {}}).first;
  }
  PreparedModel::SizeCache& cache = it->second;
  const bool need_map = dilation_map && (!cache.dilation || cache.dilation->margin() != config_.dilation_iterations);
  const bool need_tiles = mask_tiles && !cache.mask_tiles;
  if (need_map || need_tiles) {
    // Once per size: the chart layout is fixed, so these are computed on the CPU and kept.
    auto positions = read_texture_float(resources_->get(cache.positions)->texture, 4);
    if (!positions) return positions.error();
    if (need_map) {
      anim::Image coverage{"coverage", positions->width, positions->height, 1, {}};
      coverage.pixels.resize(static_cast<std::size_t>(positions->width) * positions->height);
      for (std::size_t i = 0; i < coverage.pixels.size(); ++i) {
        coverage.pixels[i] = positions->pixels[4 * i + 3] >= 0.5f ? 255 : 0;
      }
      auto made = DilationMap::create(coverage, config_.dilation_iterations);
      if (!made) return made.error();
      cache.dilation = std::make_unique<DilationMap>(std::move(made).value());
      // Where each image mask is non-zero, and 1: the filter shades a layer only where its mask
      // reaches, and reads no mask where it is full.
      cache.image_mask_tiles.clear();
      for (const auto& [name, texture] : model.masks_) {
        auto red = read_texture(texture.id(), 1);
        if (!red) return Error{"model: mask '" + name + "': " + red.error().message};
        PreparedModel::SizeCache::ImageMaskTiles tiles{TileSet(size, size, DilationMap::tile_size),
                                                       TileSet(size, size, DilationMap::tile_size, true)};
        tiles.non_zero.add_non_zero(red->pixels.data(), red->width, red->height);
        tiles.full.keep_full(red->pixels.data(), red->width, red->height);
        cache.image_mask_tiles.push_back(std::move(tiles));
      }
    }
    if (need_tiles) {
      auto made = PositionTiles::create(*positions, 8);
      if (!made) return made.error();
      cache.mask_tiles = std::make_unique<PositionTiles>(std::move(made).value());
    }
  }
  return &cache;
}

Status TextureVariator::validate(const PreparedModel& model, const TextureVariation& variation) const {
  for (std::size_t m = 0; m < variation.modifiers.size(); ++m) {
    const TextureModifier& modifier = variation.modifiers[m];
    const std::string where = "texture variation: modifier " + std::to_string(m);
    if (!std::isfinite(modifier.lightness)) return Error{where + ": lightness: not finite"};
    if (!std::isfinite(modifier.saturation)) return Error{where + ": saturation: not finite"};
    for (const std::string& name : modifier.image_masks) {
      if (model.mask_texture(name) != 0) continue;
      std::string known;
      for (const std::string& have : model.mask_names()) known += (known.empty() ? "" : ", ") + have;
      return Error{where + ": image mask '" + name + "': the model has no such mask (it has: " +
                   (known.empty() ? std::string("none") : known) + ")"};
    }
    for (std::size_t p = 0; p < modifier.procedural.size(); ++p) {
      Status status = check_procedural(modifier.procedural[p], where + ": procedural " + std::to_string(p));
      if (!status) return status;
    }
  }
  return Ok{};
}

// A job's state. Stages run in order: for each chunk of at most per_pass layers (modifiers),
// one mask step per layer with procedural masks, then its filter step; then the dilation gather
// (mesh passes only) and the mipmaps.
struct VariationJob::State {
  enum class Stage : std::uint8_t { masks, filter, dilation, mipmaps, finished, failed };

  State(const TextureVariator& variator, ResourceManager& resources, bool timed)
      : variator(&variator), resources(&resources), output(resources), spare(resources), masks(resources),
        clock(&stats, timed) {}

  const TextureVariator* variator;
  ResourceManager* resources;
  const PreparedModel* model = nullptr;
  std::vector<TextureModifier> layers;  // the enabled modifiers, in order
  int size = 0;
  int filter_slices = 1;  // steps of the dilating filter draw
  int mask_size = 0;
  bool full_screen = false;
  bool tiled_masks = false;
  bool dilate = false;
  int per_pass = 1;      // layers per filter draw
  int chunks = 1;        // filter draws
  int after_filters = 0; // 1: the last filter lands in the spare and a gather dilates it
  const PreparedModel::SizeCache* cache = nullptr;       // the output size's
  const PreparedModel::SizeCache* mask_cache = nullptr;  // the masks' size's
  HeldTargets output;
  TargetHandle output_handle;
  HeldTargets spare;
  TargetHandle spare_handle;
  std::uint32_t source = 0;  // what the next filter draw reads
  Stage stage = Stage::masks;

  // The chunk under way: layers [begin, end), its mask targets and blend inputs.
  int chunk = 0;
  bool chunk_started = false;
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t next_layer = 0;  // the next layer whose masks are to be drawn
  HeldTargets masks;
  // Packed (VariatorConfig::pack_masks): layer begin + i's whole mask in channel c % 4 of
  // shared[c / 4] (c = packed_channel[i] ≥ 0), or its lone image mask, or none (packed_layers[i]
  // as the filter reads it). Else, when shared is not empty: the layers' procedural unions, 4 to
  // a target, a channel each (target next_channel / 4, channel next_channel % 4), blended with
  // their image masks by the filter.
  bool packed_chunk = false;
  std::vector<int> packed_channel;               // per layer of the chunk: its channel, or −1
  std::vector<PackedFilterLayer> packed_layers;  // per layer of the chunk: its mask, its tiles below
  std::vector<std::optional<TileSet>> packed_tiles;  // per layer: where its mask can be non-zero
  std::vector<std::optional<TileSet>> packed_full;   // and where it is 1 throughout
  std::vector<std::vector<TileRects>> packed_within;  // per layer: its procedural masks' rects_within()
  std::vector<TargetHandle> shared;
  int next_channel = 0;
  std::vector<std::vector<BlendInput>> inputs_of;      // per layer of the chunk
  std::vector<std::vector<TargetHandle>> procedural_of;  // per layer: its own procedural targets
  std::vector<FusedFilterLayer> filter_layers;  // the chunk's filter, made at its first slice
  int filter_slice = 0;                         // the next slice of the chunk's filter draw
  bool chunk_filtered = false;                  // the chunk's last filter slice is drawn

  VariationStats stats;
  PassClock clock;
  int steps_total = 0;

  // Sets up chunk `c`: its layers, and whether it starts with a mask step.
  void enter_chunk(int c) {
    chunk = c;
    chunk_started = false;
    chunk_filtered = false;
    begin = static_cast<std::size_t>(c) * static_cast<std::size_t>(per_pass);
    end = std::min(layers.size(), begin + static_cast<std::size_t>(per_pass));
    next_layer = begin;
    stage = next_mask_layer() < end ? Stage::masks : Stage::filter;
  }
  // The first layer at or after next_layer with procedural masks (end if none).
  [[nodiscard]] std::size_t next_mask_layer() const {
    std::size_t l = next_layer;
    while (l < end && layers[l].procedural.empty()) ++l;
    return l;
  }
  // Lets go of everything: a failed job holds nothing.
  void fail() {
    masks.release_all();
    spare.release_all();
    output.release_all();
    output_handle = {};
    stage = Stage::failed;
  }
};

VariationJob::VariationJob(std::unique_ptr<State> state) : state_(std::move(state)) {}
VariationJob::VariationJob(VariationJob&&) noexcept = default;
VariationJob& VariationJob::operator=(VariationJob&&) noexcept = default;
VariationJob::~VariationJob() = default;

Status VariationJob::step() {
  assert(state_ && !done() && "VariationJob::step: the job is finished, failed or moved from");
  return state_->variator->advance(*state_);
}

bool VariationJob::done() const {
  return !state_ || state_->stage == State::Stage::finished || state_->stage == State::Stage::failed;
}

bool VariationJob::failed() const { return state_ && state_->stage == State::Stage::failed; }
int VariationJob::steps_done() const { return state_ ? state_->stats.steps : 0; }
int VariationJob::steps_total() const { return state_ ? state_->steps_total : 0; }

TargetHandle VariationJob::take() {
  if (!state_ || state_->stage != State::Stage::finished) return {};
  const TargetHandle handle = state_->output_handle;
  state_->output.dismiss();
  state_->output_handle = {};
  return handle;
}

const VariationStats& VariationJob::stats() const {
  assert(state_ && "VariationJob::stats: a moved-from job");
  return state_->stats;
}

Result<TargetHandle> TextureVariator::generate(const PreparedModel& model, const TextureVariation& variation,
                                               int size, OwnerId owner, VariationStats* stats, bool timed) const {
  if (stats != nullptr) *stats = VariationStats{};
  // Every step at once: the filter in one draw, as slices would only add their bookkeeping.
  auto job = start(model, variation, size, owner, timed, 1);
  if (!job) return job.error();
  while (!job->done()) {
    if (Status status = job->step(); !status) return status.error();
  }
  if (stats != nullptr) *stats = job->stats();
  return job->take();
}

Result<VariationJob> TextureVariator::begin(const PreparedModel& model, const TextureVariation& variation, int size,
                                            OwnerId owner, bool timed) const {
  return start(model, variation, size, owner, timed, config_.filter_slices);
}

Result<VariationJob> TextureVariator::start(const PreparedModel& model, const TextureVariation& variation, int size,
                                            OwnerId owner, bool timed, int slices) const {
  if (size <= 0) return Error{"texture variation: size: " + std::to_string(size) + " (must be positive)"};
  if (max_texture_size_ > 0 && size > max_texture_size_) {
    return Error{"texture variation: size: " + std::to_string(size) + " exceeds the GPU's maximum of " +
                 std::to_string(max_texture_size_)};
  }
  if (owner == 0) return Error{"texture variation: owner: 0 (the output texture needs an owner)"};
  if (Status status = validate(model, variation); !status) return status.error();

  ResourceManager& resources = *resources_;
  auto job = std::make_unique<VariationJob::State>(*this, resources, timed);
  VariationJob::State& j = *job;
  j.model = &model;
  j.size = size;
  j.filter_slices = slices;
  for (const TextureModifier& modifier : variation.modifiers) {
    if (modifier.enabled) j.layers.push_back(modifier);
  }
  j.per_pass = config_.fuse_filters ? filter_.layers_per_pass() : 1;
  j.chunks = std::max(1, (static_cast<int>(j.layers.size()) + j.per_pass - 1) / j.per_pass);
  j.dilate = config_.dilation_iterations > 0;
  j.mask_size = std::max(1, size / config_.mask_downscale);
  j.full_screen = config_.full_screen_passes;
  j.tiled_masks = j.full_screen && config_.restrict_to_bounds;
  if (j.full_screen || j.dilate) {
    auto made = size_cache(model, size, j.dilate, false, false);
    if (!made) return made.error();
    j.cache = *made;
  }
  bool needs_masks = false;
  for (const TextureModifier& m : j.layers) needs_masks = needs_masks || !m.procedural.empty();
  if (j.full_screen && needs_masks) {
    auto for_masks = size_cache(model, j.mask_size, false, j.tiled_masks, j.mask_size != size);
    if (!for_masks) return for_masks.error();
    j.mask_cache = *for_masks;
  }

  auto output = resources.acquire(TargetKey{size, size, TextureFormat::rgba8, true}, owner);
  if (!output) return output.error();
  j.output.add(*output);
  j.output_handle = *output;
  // Full-screen, the last filter draw dilates as it goes and lands in the output; drawn over the
  // mesh, the last draw lands in the spare and one gather dilates it into the output.
  j.after_filters = (!j.full_screen && j.dilate) ? 1 : 0;
  if (j.after_filters > 0 || j.chunks > 1) {
    auto spare = resources.acquire(TargetKey{size, size, TextureFormat::rgba8, false});
    if (!spare) return spare.error();
    j.spare.add(*spare);
    j.spare_handle = *spare;
  }
  j.source = model.base_texture();

  for (const TextureModifier& m : j.layers) j.steps_total += m.procedural.empty() ? 0 : 1;
  j.steps_total += j.chunks + j.after_filters + 1;
  j.steps_total += filter_slices(j, j.chunks - 1) - 1;  // only the last chunk's filter dilates
  j.enter_chunk(0);
  return VariationJob(std::move(job));
}

Status TextureVariator::advance(VariationJob::State& j) const {
  using Stage = VariationJob::State::Stage;
  j.clock.start();
  Status status = Ok{};
  switch (j.stage) {
    case Stage::masks: {
      if (!j.chunk_started) status = start_chunk(j);
      const std::size_t layer = j.next_mask_layer();
      if (status) status = draw_masks(j, layer);
      if (status) {
        j.next_layer = layer + 1;
        if (j.next_mask_layer() >= j.end) j.stage = Stage::filter;
      }
      break;
    }
    case Stage::filter: {
      if (!j.chunk_started) status = start_chunk(j);
      if (status) status = filter_chunk(j);
      if (status && j.chunk_filtered) {
        if (j.chunk + 1 < j.chunks) {
          j.enter_chunk(j.chunk + 1);
        } else {
          j.stage = j.after_filters > 0 ? Stage::dilation : Stage::mipmaps;
        }
      }
      break;
    }
    case Stage::dilation: {
      const RenderTarget& output = *resources_->get(j.output_handle);
      dilation_.gather(j.source, *j.cache->dilation, output);
      j.clock.mark(VariationPass::dilation);
      j.stage = Stage::mipmaps;
      break;
    }
    case Stage::mipmaps: {
      mipmaps_.generate(*resources_->get(j.output_handle));
      j.clock.mark(VariationPass::mipmaps);
      j.spare.release_all();
      j.stage = Stage::finished;
      break;
    }
    case Stage::finished:
    case Stage::failed: assert(false && "VariationJob::step: nothing left to do"); break;
  }
  ++j.stats.steps;
  if (!status) j.fail();
  return status;
}

Status TextureVariator::start_chunk(VariationJob::State& j) const {
  ResourceManager& resources = *resources_;
  j.chunk_started = true;
  j.inputs_of.assign(j.end - j.begin, {});
  j.procedural_of.assign(j.end - j.begin, {});
  j.shared.clear();
  j.next_channel = 0;
  j.packed_chunk = false;
  // Packed when the masks' grid divides the output's (a mask texel covers whole texels of it).
  const bool divides = j.mask_size * config_.mask_downscale == j.size;
  if (j.tiled_masks && config_.fuse_procedural && config_.pack_masks && divides) {
    if (Status packed = start_packed_chunk(j); !packed || j.packed_chunk) return packed;
  }
  // Every modifier's union goes into a channel of an RGBA8 target (4 to a target) when the filter
  // blends every layer itself: one texture to read per 4 modifiers, and, whatever the number of
  // masked modifiers, one target key (the spare's at full mask size), so the pool keeps a few
  // copies of one key instead of up to one r8 target per modifier that churn its free stack.
  if (j.tiled_masks && config_.fuse_procedural) {
    int with_masks = 0;
    bool fits = true;
    std::vector<std::uint32_t> images;
    for (std::size_t m = j.begin; m < j.end; ++m) {
      const TextureModifier& modifier = j.layers[m];
      with_masks += modifier.procedural.empty() ? 0 : 1;
      const std::size_t count = (modifier.procedural.empty() ? 0 : 1) + modifier.image_masks.size();
      fits = fits && static_cast<int>(count) <= blender_.units();
      for (const std::string& name : modifier.image_masks) {
        const std::uint32_t t = j.model->mask_texture(name);
        if (std::find(images.begin(), images.end(), t) == images.end()) images.push_back(t);
      }
    }
    const int targets = (with_masks + 3) / 4;
    if (fits && with_masks >= 1 && targets + static_cast<int>(images.size()) <= filter_.mask_units()) {
      for (int t = 0; t < targets; ++t) {
        auto target = resources.acquire(TargetKey{j.mask_size, j.mask_size, TextureFormat::rgba8, false});
        if (!target) return target.error();
        j.masks.add(*target);
        j.shared.push_back(*target);
        detail::bind_target(*resources.get(*target));
        detail::clear_bound_target();
      }
    }
  }
  // Layers without procedural masks have only their image masks.
  for (std::size_t m = j.begin; m < j.end; ++m) {
    if (!j.layers[m].procedural.empty()) continue;
    for (const std::string& name : j.layers[m].image_masks) {
      j.inputs_of[m - j.begin].push_back({j.model->mask_texture(name), MaskRole::restrict});
    }
  }
  return Ok{};
}

Status TextureVariator::start_packed_chunk(VariationJob::State& j) const {
  ResourceManager& resources = *resources_;
  const std::size_t count = j.end - j.begin;
  if (count > static_cast<std::size_t>(ColourFilterPass::max_layers)) return Ok{};  // two targets at most
  // Masks made smaller than the output: the unions are drawn alone, and the filter multiplies
  // each by its image masks at the output's resolution.
  const bool downscaled = j.mask_size != j.size;
  bool masked = false;
  for (std::size_t m = j.begin; m < j.end; ++m) {
    const TextureModifier& modifier = j.layers[m];
    if (modifier.image_masks.size() > static_cast<std::size_t>(ProceduralPass::max_restricts)) return Ok{};
    masked = masked || !modifier.procedural.empty() || !modifier.image_masks.empty();
  }
  if (!masked) return Ok{};
  // A channel for each layer whose mask is made here (a union; at full size also two or more
  // image masks), in order, four to a target; per target, the image masks of those with only
  // image masks, and which channels each multiplies.
  struct Products {
    std::vector<std::uint32_t> images;
    std::vector<std::uint8_t> uses;
  };
  std::vector<Products> products;
  j.packed_channel.assign(count, -1);
  int channels = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const TextureModifier& modifier = j.layers[j.begin + i];
    const bool images_only = modifier.procedural.empty();
    if (images_only && (downscaled || modifier.image_masks.size() < 2)) continue;  // read where they lie
    const int c = channels++;
    j.packed_channel[i] = c;
    if (c % 4 == 0) products.emplace_back();
    if (!images_only) continue;
    Products& target = products.back();
    for (const std::string& name : modifier.image_masks) {
      const int k = detail::index_or_add(target.images, j.model->mask_texture(name), TextureBlender::max_products);
      if (k < 0) return Ok{};
      target.uses.resize(target.images.size());
      target.uses[static_cast<std::size_t>(k)] |= static_cast<std::uint8_t>(1u << (c % 4));
    }
  }
  // Each layer's mask as the filter reads it.
  std::vector<PackedFilterLayer> layers(count);
  for (std::size_t i = 0; i < count; ++i) {
    const TextureModifier& modifier = j.layers[j.begin + i];
    PackedFilterLayer& layer = layers[i];
    layer.lightness = modifier.lightness;
    layer.saturation = modifier.saturation;
    if (j.packed_channel[i] >= 0) {
      layer.channel = j.packed_channel[i] % 4;  // the texture once the targets exist
      if (downscaled) {
        for (const std::string& name : modifier.image_masks) layer.restrict_by.push_back(j.model->mask_texture(name));
      }
    } else if (!modifier.image_masks.empty()) {
      // Image masks alone (the parade's body and mane): the first read where it lies, times the
      // others.
      layer.mask = j.model->mask_texture(modifier.image_masks[0]);
      for (std::size_t k = 1; k < modifier.image_masks.size(); ++k) {
        layer.restrict_by.push_back(j.model->mask_texture(modifier.image_masks[k]));
      }
    }
  }
  if (static_cast<int>(packed_units(layers)) > filter_.mask_units()) return Ok{};

  j.packed_chunk = true;
  for (const Products& product : products) {
    auto target = resources.acquire(TargetKey{j.mask_size, j.mask_size, TextureFormat::rgba8, false});
    if (!target) return target.error();
    j.masks.add(*target);
    j.shared.push_back(*target);
    const RenderTarget& rt = *resources.get(*target);
    detail::bind_target(rt);
    detail::clear_bound_target();  // every mask starts empty
    if (!product.images.empty()) {
      if (Status made = blender_.multiply_into_channels(product.images, product.uses, rt); !made) return made;
      j.clock.mark(VariationPass::blend);
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (j.packed_channel[i] >= 0) {
      layers[i].mask = resources.get(j.shared[static_cast<std::size_t>(j.packed_channel[i] / 4)])->texture;
    }
  }
  j.packed_layers = std::move(layers);
  // With the dilation map's tiles to shade by: where each layer's mask can be non-zero (a
  // union's tiles, reached by the bilinear reads of a smaller mask, times its image masks') and
  // where it is 1 (where its image masks alone all are).
  j.packed_tiles.assign(count, std::nullopt);
  j.packed_full.assign(count, std::nullopt);
  // Each procedural mask's tiles, found once: drawn over by draw_masks(), and made into the
  // layer's tiles here (none for a mask that is 0 everywhere).
  j.packed_within.assign(count, {});
  for (std::size_t i = 0; i < count; ++i) {
    for (const ProceduralTexture& texture : j.layers[j.begin + i].procedural) {
      const PositionTiles& mask_tiles = *j.mask_cache->mask_tiles;  // a chunk with masks has them
      j.packed_within[i].push_back(is_zero_everywhere(texture)
                                       ? TileRects(mask_tiles.width(), mask_tiles.height(), mask_tiles.tile())
                                       : mask_tiles.rects_within(texture.bounds_min, texture.bounds_max));
    }
  }
  const DilationMap* map = j.cache != nullptr ? j.cache->dilation.get() : nullptr;
  const int scale = config_.mask_downscale;  // the output's texels per mask texel, across
  for (std::size_t i = 0; i < count; ++i) {
    const TextureModifier& modifier = j.layers[j.begin + i];
    PackedFilterLayer& layer = j.packed_layers[i];
    if (map == nullptr || layer.mask == 0) continue;
    const bool images_only = modifier.procedural.empty();
    const auto& image_tiles = j.cache->image_mask_tiles;
    TileSet& tiles = j.packed_tiles[i].emplace(j.size, j.size, DilationMap::tile_size, images_only);
    layer.tiles = &tiles;  // the job's state stays put (VariationJob holds it by pointer)
    for (const TileRects& within : j.packed_within[i]) {
      for (const TexelRect& r : within.rects()) {
        tiles.add_texels(r.x0 * scale, r.y0 * scale, r.x1 * scale, r.y1 * scale);
      }
    }
    if (downscaled && !images_only) tiles = tiles.grown(1);  // a sampled texel reads its neighbours
    // validate() knows every name.
    for (const std::string& name : modifier.image_masks) tiles.intersect(image_tiles[j.model->mask_index(name)].non_zero);
    if (!images_only) continue;
    TileSet& full = j.packed_full[i].emplace(j.size, j.size, DilationMap::tile_size, true);
    layer.full = &full;
    for (const std::string& name : modifier.image_masks) full.intersect(image_tiles[j.model->mask_index(name)].full);
  }
  return Ok{};
}

Status TextureVariator::draw_masks(VariationJob::State& j, std::size_t layer) const {
  ResourceManager& resources = *resources_;
  const TextureModifier& modifier = j.layers[layer];
  std::vector<BlendInput>& inputs = j.inputs_of[layer - j.begin];
  VariationStats& stats = j.stats;
  if (j.packed_chunk) {
    const std::size_t i = layer - j.begin;
    // The union times its image masks; smaller than the output, the union alone (the filter
    // meets it with its image masks at the output's size).
    std::vector<std::uint32_t> images;
    if (j.mask_size == j.size) {
      for (const std::string& name : modifier.image_masks) images.push_back(j.model->mask_texture(name));
    }
    auto shaded = procedural_.render_tiles(
        resources.get(j.mask_cache->positions)->texture, *j.mask_cache->mask_tiles, modifier.procedural,
        *resources.get(j.shared[static_cast<std::size_t>(j.packed_channel[i] / 4)]), j.packed_channel[i] % 4,
        images, j.packed_within[i]);
    if (!shaded) return shaded.error();
    stats.procedural_triangles += *shaded;
    j.clock.mark(VariationPass::procedural);
    return Ok{};
  }
  if (!j.shared.empty()) {
    const RenderTarget& rt = *resources.get(j.shared[static_cast<std::size_t>(j.next_channel / 4)]);
    const int channel = j.next_channel++ % 4;
    auto shaded = procedural_.render_tiles(resources.get(j.mask_cache->positions)->texture, *j.mask_cache->mask_tiles,
                                           modifier.procedural, rt, channel);
    if (!shaded) return shaded.error();
    stats.procedural_triangles += *shaded;
    inputs.push_back({rt.texture, MaskRole::unite, channel});
    j.clock.mark(VariationPass::procedural);
  } else {
    const std::size_t targets_needed = config_.fuse_procedural ? 1 : modifier.procedural.size();
    for (std::size_t t = 0; t < targets_needed; ++t) {
      auto target = resources.acquire(TargetKey{j.mask_size, j.mask_size, TextureFormat::r8, false});
      if (!target) return target.error();
      j.masks.add(*target);
      j.procedural_of[layer - j.begin].push_back(*target);
      const RenderTarget& rt = *resources.get(*target);
      const std::span<const ProceduralTexture> all(modifier.procedural);
      const std::span<const ProceduralTexture> drawn_here = config_.fuse_procedural ? all : all.subspan(t, 1);
      const std::uint32_t positions = j.full_screen ? resources.get(j.mask_cache->positions)->texture : 0;
      if (j.tiled_masks) {
        auto shaded = procedural_.render_tiles(positions, *j.mask_cache->mask_tiles, drawn_here, rt);
        if (!shaded) return shaded.error();
        stats.procedural_triangles += *shaded;
      } else if (j.full_screen) {
        stats.procedural_triangles +=
            procedural_.render_mapped(j.model->mesh(), positions, drawn_here, rt, config_.restrict_to_bounds);
      } else {
        stats.procedural_triangles += procedural_.render(j.model->mesh(), drawn_here, rt, config_.restrict_to_bounds);
      }
      inputs.push_back({rt.texture, MaskRole::unite});
    }
    j.clock.mark(VariationPass::procedural, static_cast<int>(targets_needed));
  }
  for (const std::string& name : modifier.image_masks) {
    inputs.push_back({j.model->mask_texture(name), MaskRole::restrict});
  }
  return Ok{};
}

Status TextureVariator::filter_chunk(VariationJob::State& j) const {
  ResourceManager& resources = *resources_;
  const int remaining = j.chunks - 1 - j.chunk;
  const DilationMap* dilation = j.full_screen && remaining == 0 && j.dilate ? j.cache->dilation.get() : nullptr;
  const int slices = filter_slices(j, j.chunk);
  if (j.filter_slice == 0 && !j.packed_chunk) {
    if (Status prepared = prepare_filter(j); !prepared) return prepared;
  }
  const RenderTarget* surfaces[2] = {resources.get(j.output_handle),
                                     j.spare_handle ? resources.get(j.spare_handle) : nullptr};
  const RenderTarget* destination = surfaces[(j.after_filters + remaining) % 2];
  Status filtered = Ok{};
  if (j.packed_chunk) {
    // Every packed chunk through the map, so the tiles of each are shaded with the layers they
    // meet only (the map dilates an earlier chunk's margin for nothing: the next reads the charts).
    const DilationMap* map = j.dilate ? j.cache->dilation.get() : nullptr;
    filtered = filter_.apply_packed(resources.get(j.cache->positions)->texture, map, j.source, j.packed_layers,
                                    *destination, j.filter_slice, slices);
  } else if (j.full_screen) {
    filtered = filter_.apply_fused(resources.get(j.cache->positions)->texture, dilation, j.source, j.filter_layers,
                                   *destination, j.filter_slice, slices);
  } else {
    std::vector<FilterLayer> plain;
    for (const FusedFilterLayer& layer : j.filter_layers) {
      plain.push_back({layer.lightness, layer.saturation, layer.masks.empty() ? 0u : layer.masks[0].texture});
    }
    filtered = filter_.apply(j.model->mesh(), j.source, plain, *destination);
  }
  if (!filtered) return filtered.error();
  j.clock.mark(VariationPass::filter, j.filter_slice == 0 ? 1 : 0);  // one filter pass, however sliced
  if (++j.filter_slice < slices) return Ok{};
  j.filter_slice = 0;
  j.chunk_filtered = true;
  j.source = destination->texture;
  j.masks.release_all();
  j.inputs_of.clear();
  j.procedural_of.clear();
  j.filter_layers.clear();
  return Ok{};
}

int TextureVariator::filter_slices(const VariationJob::State& j, int chunk) const {
  const bool last = chunk + 1 == j.chunks;
  if (!j.full_screen || !last || !j.dilate || !filter_.can_slice(j.cache->dilation.get())) return 1;
  return j.filter_slices;
}

Status TextureVariator::prepare_filter(VariationJob::State& j) const {
  ResourceManager& resources = *resources_;
  std::vector<std::vector<BlendInput>>& inputs_of = j.inputs_of;
  // Which layers the filter blends itself (full-screen only): those the blender would do in one
  // pass, as long as their distinct textures fit the filter's units; the others, most inputs
  // first, go through the blender.
  std::vector<bool> fused(inputs_of.size(), false);
  if (j.full_screen) {
    for (std::size_t l = 0; l < inputs_of.size(); ++l) {
      fused[l] = inputs_of[l].size() <= 1 || static_cast<int>(inputs_of[l].size()) <= blender_.units();
    }
    const auto distinct = [&] {
      std::vector<std::uint32_t> seen;
      for (std::size_t l = 0; l < inputs_of.size(); ++l) {
        // A layer left to the blender reads one texture, its result (or its single input).
        const std::size_t n = fused[l] ? inputs_of[l].size() : 1;
        for (std::size_t k = 0; k < n; ++k) {
          const std::uint32_t t = fused[l] ? inputs_of[l][k].texture : 0x80000000u + static_cast<std::uint32_t>(l);
          if (std::find(seen.begin(), seen.end(), t) == seen.end()) seen.push_back(t);
        }
      }
      return static_cast<int>(seen.size());
    };
    while (distinct() > filter_.mask_units()) {
      std::size_t widest = inputs_of.size();
      for (std::size_t l = 0; l < inputs_of.size(); ++l) {
        if (fused[l] && inputs_of[l].size() > 1 &&
            (widest == inputs_of.size() || inputs_of[l].size() > inputs_of[widest].size())) {
          widest = l;
        }
      }
      if (widest == inputs_of.size()) break;  // single inputs only: they fit by layers_per_pass
      fused[widest] = false;
    }
  }
  std::vector<FusedFilterLayer> layers;
  for (std::size_t l = 0; l < inputs_of.size(); ++l) {
    const TextureModifier& modifier = j.layers[j.begin + l];
    FusedFilterLayer layer{modifier.lightness, modifier.saturation, {}};
    if (fused[l] || inputs_of[l].empty()) {
      layer.masks = inputs_of[l];
    } else {
      auto blended = blender_.blend(resources, inputs_of[l], j.size, j.size);
      if (!blended) return blended.error();
      layer.masks.push_back({blended->texture, MaskRole::unite});
      if (blended->passes > 0) {
        j.masks.add(blended->target);
        // The procedural masks are consumed: back to the manager before the next modifier's.
        for (TargetHandle handle : j.procedural_of[l]) j.masks.release(handle);
        j.clock.mark(VariationPass::blend, blended->passes);
      }
    }
    layers.push_back(std::move(layer));
  }
  j.filter_layers = std::move(layers);
  return Ok{};
}

}  // namespace herd::render
