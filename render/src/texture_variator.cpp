#include "herd/render/texture_variator.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>

#include <epoxy/gl.h>

#include "herd/anim/model_queries.hpp"
#include "herd/render/image_io.hpp"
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
    if (std::isnan(t.bounds_min[axis]) || std::isnan(t.bounds_max[axis]) ||
        t.bounds_min[axis] > t.bounds_max[axis]) {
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
    stats_->milliseconds[static_cast<int>(pass)] +=
        std::chrono::duration<double, std::milli>(now - last_).count();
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
    case VariationPass::procedural:
      return "procedural";
    case VariationPass::blend:
      return "blend";
    case VariationPass::filter:
      return "filter";
    case VariationPass::mipmaps:
      return "mipmaps";
    case VariationPass::encode:
      return "encode";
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
    return Error{"texture variator: texture_units: " + std::to_string(filled.texture_units) +
                 " (needs at least 3)"};
  }
  if (filled.dilation_iterations == 0) filled.dilation_iterations = default_dilation_iterations;
  if (filled.dilation_iterations < 0) filled.dilation_iterations = 0;
  if (filled.mask_downscale == 0) filled.mask_downscale = 1;
  if (filled.filter_slices == 0) filled.filter_slices = default_filter_slices;
  if (filled.filter_slices < 1 || filled.filter_slices > 64) {
    return Error{"texture variator: filter_slices: " + std::to_string(filled.filter_slices) +
                 " (must be 1 to 64)"};
  }
  if (filled.encode_slices == 0) filled.encode_slices = default_encode_slices;
  if (filled.encode_slices < 1 || filled.encode_slices > 64) {
    return Error{"texture variator: encode_slices: " + std::to_string(filled.encode_slices) +
                 " (must be 1 to 64)"};
  }
  if (filled.mask_downscale != 1 && filled.mask_downscale != 2 && filled.mask_downscale != 4) {
    return Error{"texture variator: mask_downscale: " + std::to_string(filled.mask_downscale) +
                 " (must be 1, 2 or 4)"};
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
  std::optional<CoatEncoder> encoder;
  if (filled.coat_format != CoatFormat::rgba8) {
    auto made = CoatEncoder::create();
    if (!made) return made.error();
    encoder.emplace(std::move(made).value());
  }
  return TextureVariator(resources, std::move(procedural).value(), std::move(positions).value(),
                         std::move(blender).value(), std::move(filter).value(), std::move(dilation).value(),
                         std::move(mipmaps).value(), std::move(encoder), filled, info.max_texture_size);
}

Result<PreparedModel> TextureVariator::prepare(const anim::Model& model) const {
  auto data = collect_uv_mesh(model);
  if (!data) return data.error();

  // The coat every scene and the renderer read too; a model with no base-colour texture varies
  // the flat coat of its colours (the scenes bake it at their texture size first).
  anim::Image flat_coat;
  const anim::Image* base_image = nullptr;
  if (auto base_index = anim::base_coat_index(model)) {
    base_image = &model.images[*base_index];
  } else {
    auto flat = anim::base_coat_image(model, default_flat_coat_size);
    if (!flat) return flat.error();
    flat_coat = std::move(flat).value();
    base_image = &flat_coat;
  }

  PreparedModel prepared;
  prepared.cache_ = std::make_unique<PreparedModel::Cache>();
  prepared.cache_->resources = resources_;
  auto mesh = UvMesh::create(std::move(data).value());
  if (!mesh) return mesh.error();
  prepared.mesh_ = std::make_unique<UvMesh>(std::move(mesh).value());

  auto base = upload_texture(*base_image, true);
  if (!base) return Error{"model: base texture '" + base_image->name + "': " + base.error().message};
  prepared.base_ = std::move(base).value();
  prepared.base_width_ = base_image->width;
  prepared.base_height_ = base_image->height;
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
    TargetHandle positions = *target;
    positions_.render(model.mesh(), *resources_->get(positions));
    if (dilated) {
      // Masks rendered smaller than the output are sampled bilinearly: positions extrapolated a
      // few texels past the charts keep the texels at a chart's edge from averaging in zeros.
      auto spare = resources_->acquire(target_key, PreparedModel::cache_owner);
      if (!spare) {
        resources_->release(positions);
        return spare.error();
      }
      const int landed = dilation_.run(*resources_->get(positions), *resources_->get(*spare), 2);
      // Keep whichever holds the result.
      if (landed == 1) std::swap(positions, *spare);
      resources_->release(*spare);
    }
    it = sizes.emplace(key, PreparedModel::SizeCache{positions, SizeLayout{}}).first;
  }
  PreparedModel::SizeCache& cache = it->second;
  SizeLayout& layout = cache.layout;
  const bool need_map =
      dilation_map && (!layout.dilation || layout.dilation->margin() != config_.dilation_iterations);
  const bool need_tiles = mask_tiles && !layout.mask_tiles;
  if (need_map || need_tiles) {
    // Once per size: the chart layout is fixed, so these are computed on the CPU and kept.
    auto positions = read_texture_float(resources_->get(cache.positions)->texture, 4);
    if (!positions) return positions.error();
    if (need_map) {
      auto made = DilationMap::create(coverage_of(*positions), config_.dilation_iterations);
      if (!made) return made.error();
      layout.dilation = std::move(made).value();
      // Where each image mask is non-zero, and 1: the filter shades a layer only where its mask
      // reaches, and reads no mask where it is full.
      layout.image_masks.clear();
      for (const auto& [name, texture] : model.masks_) {
        auto red = read_texture(texture.id(), 1);
        if (!red) return Error{"model: mask '" + name + "': " + red.error().message};
        layout.image_masks.push_back(image_mask_tiles(*red, size));
      }
    }
    if (need_tiles) {
      auto made = PositionTiles::create(*positions, 8);
      if (!made) return made.error();
      layout.mask_tiles = std::move(made).value();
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

// A job's state: its plan, the step it is at, and the targets it holds.
struct VariationJob::State {
  State(const TextureVariator& variator, ResourceManager& resources, bool timed)
      : variator(&variator),
        resources(&resources),
        output(resources),
        spare(resources),
        masks(resources),
        encoded(resources),
        clock(&stats, timed) {}

  const TextureVariator* variator;
  ResourceManager* resources;
  const PreparedModel* model = nullptr;
  OwnerId owner = 0;
  std::vector<TextureModifier> layers;  // the enabled modifiers, in order
  CoatPlan plan;
  std::size_t next_step = 0;
  bool failed = false;
  const PreparedModel::SizeCache* cache = nullptr;       // the output size's
  const PreparedModel::SizeCache* mask_cache = nullptr;  // the masks' size's (with procedural masks)
  HeldTargets output;
  TargetHandle output_handle;
  HeldTargets spare;  // with two chunks or more: the filter draws alternate with the output
  TargetHandle spare_handle;
  std::uint32_t source = 0;  // what the next filter draw reads
  // The chunk under way: its mask targets (in the plan's order) and its folded image masks.
  HeldTargets masks;
  std::vector<TargetHandle> mask_targets;
  std::vector<std::uint32_t> folded;
  // With a compressed coat format: the coat's blocks, from the first encoding step; the job's
  // output after the last one.
  HeldTargets encoded;
  TargetHandle encoded_handle;
  int encode_slices = 0;

  VariationStats stats;
  PassClock clock;

  // Lets go of everything: a failed job holds nothing.
  void fail() {
    encoded.release_all();
    encoded_handle = {};
    masks.release_all();
    spare.release_all();
    output.release_all();
    output_handle = {};
    failed = true;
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
  return !state_ || state_->failed || state_->next_step == state_->plan.steps.size();
}

bool VariationJob::failed() const { return state_ && state_->failed; }
int VariationJob::steps_done() const { return state_ ? state_->stats.steps : 0; }
int VariationJob::steps_total() const { return state_ ? static_cast<int>(state_->plan.steps.size()) : 0; }

TargetHandle VariationJob::take() {
  if (!state_ || state_->failed || !done()) return {};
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
                                               int size, OwnerId owner, VariationStats* stats,
                                               bool timed) const {
  if (stats != nullptr) *stats = VariationStats{};
  // Every step at once: the filter in one draw, as slices would only add their bookkeeping.
  return run_to_end(start(model, variation, size, owner, timed, 1, 1), stats);
}

Result<TargetHandle> TextureVariator::run_to_end(Result<VariationJob> job, VariationStats* stats) {
  if (!job) return job.error();
  while (!job->done()) {
    if (Status status = job->step(); !status) return status.error();
  }
  if (stats != nullptr) *stats = job->stats();
  return job->take();
}

Result<TargetHandle> TextureVariator::generate_over(const PreparedModel& model, std::uint32_t source,
                                                    const TextureVariation& variation, int size, OwnerId owner) const {
  Result<TextureLevelInfo> level = texture_level_info(source, 0);
  if (!level) return Error{"texture variation: source: " + level.error().message};
  if (level->channels != 4 || level->is_float) {
    return Error{"texture variation: source: not an RGBA8 texture (" + std::to_string(level->channels) +
                 (level->channels == 1 ? " channel" : " channels") + (level->is_float ? ", float" : "") + ")"};
  }
  return run_to_end(start(model, variation, size, owner, false, 1, 1, source));
}

Result<VariationJob> TextureVariator::begin(const PreparedModel& model, const TextureVariation& variation,
                                            int size, OwnerId owner, bool timed) const {
  return start(model, variation, size, owner, timed, config_.filter_slices, config_.encode_slices);
}

Status TextureVariator::check_output(int size, OwnerId owner) const {
  if (size <= 0) return Error{"texture variation: size: " + std::to_string(size) + " (must be positive)"};
  if (max_texture_size_ > 0 && size > max_texture_size_) {
    return Error{"texture variation: size: " + std::to_string(size) + " exceeds the GPU's maximum of " +
                 std::to_string(max_texture_size_)};
  }
  if (size % config_.mask_downscale != 0) {
    return Error{"texture variation: size: " + std::to_string(size) +
                 " is not a multiple of the mask scale " + std::to_string(config_.mask_downscale)};
  }
  if (owner == 0) return Error{"texture variation: owner: 0 (the output texture needs an owner)"};
  return Ok{};
}

Result<TargetHandle> TextureVariator::mask(const PreparedModel& model, const TextureModifier& modifier, int size,
                                           OwnerId owner) const {
  if (Status checked = check_output(size, owner); !checked) return checked.error();
  TextureVariation alone;
  alone.modifiers.push_back(modifier);
  if (Status valid = validate(model, alone); !valid) return valid.error();
  if (modifier.procedural.empty()) return Error{"texture variation: mask: the modifier has no procedural texture"};
  if (modifier.image_masks.size() > static_cast<std::size_t>(ProceduralPass::max_restricts)) {
    return Error{"texture variation: mask: more than " + std::to_string(ProceduralPass::max_restricts) +
                 " image masks to show at once"};
  }
  auto cache = size_cache(model, size, false, true, false);
  if (!cache) return cache.error();
  auto target = resources_->acquire(TargetKey{size, size, TextureFormat::r8, false}, owner);
  if (!target) return target.error();
  std::vector<std::uint32_t> images;
  for (const std::string& name : modifier.image_masks) images.push_back(model.mask_texture(name));
  auto shaded = procedural_.render_tiles(resources_->get((*cache)->positions)->texture, *(*cache)->layout.mask_tiles,
                                         modifier.procedural, *resources_->get(*target), -1, images);
  if (!shaded) {
    resources_->release(*target);
    return shaded.error();
  }
  return *target;
}

Result<VariationJob> TextureVariator::start(const PreparedModel& model, const TextureVariation& variation,
                                            int size, OwnerId owner, bool timed, int filter_slices,
                                            int encode_slices, std::uint32_t source) const {
  if (Status checked = check_output(size, owner); !checked) return checked.error();
  if (Status status = validate(model, variation); !status) return status.error();

  ResourceManager& resources = *resources_;
  auto job = std::make_unique<VariationJob::State>(*this, resources, timed);
  VariationJob::State& j = *job;
  j.model = &model;
  j.owner = owner;
  std::vector<std::vector<int>> image_masks;
  bool procedural = false;
  for (const TextureModifier& modifier : variation.modifiers) {
    if (!modifier.enabled) continue;
    j.layers.push_back(modifier);
    procedural = procedural || !modifier.procedural.empty();
    std::vector<int>& indices = image_masks.emplace_back();
    // validate() knows every name.
    for (const std::string& name : modifier.image_masks)
      indices.push_back(static_cast<int>(model.mask_index(name)));
  }
  const bool dilate = config_.dilation_iterations > 0;
  const int mask_size = size / config_.mask_downscale;
  auto made = size_cache(model, size, dilate, false, false);
  if (!made) return made.error();
  j.cache = *made;
  if (procedural) {
    auto for_masks = size_cache(model, mask_size, false, true, mask_size != size);
    if (!for_masks) return for_masks.error();
    j.mask_cache = *for_masks;
  }
  CoatPlanInput input;
  input.layers = j.layers;
  input.image_masks = image_masks;
  input.model_masks = static_cast<int>(model.masks_.size());
  input.size = size;
  input.mask_scale = config_.mask_downscale;
  input.mask_layout = j.mask_cache != nullptr ? &j.mask_cache->layout : nullptr;
  input.layout = &j.cache->layout;
  input.filter_slices = filter_.can_slice(dilate ? &*j.cache->layout.dilation : nullptr) ? filter_slices : 1;
  input.encode_slices = encoder_ ? encode_slices : 0;
  input.limits = {filter_.layers_per_pass(), filter_.mask_units()};
  auto plan = plan_coat(input);
  if (!plan) return plan.error();
  j.plan = std::move(plan).value();
  j.encode_slices = input.encode_slices;

  auto output = resources.acquire(TargetKey{size, size, TextureFormat::rgba8, true}, owner);
  if (!output) return output.error();
  j.output.add(*output);
  j.output_handle = *output;
  if (j.plan.chunks.size() > 1) {
    auto spare = resources.acquire(TargetKey{size, size, TextureFormat::rgba8, false});
    if (!spare) return spare.error();
    j.spare.add(*spare);
    j.spare_handle = *spare;
  }
  j.source = source != 0 ? source : model.base_texture();
  return VariationJob(std::move(job));
}

Status TextureVariator::advance(VariationJob::State& j) const {
  j.clock.start();
  const std::size_t s = j.next_step;
  const CoatStep& step = j.plan.steps[s];
  Status status = Ok{};
  if (j.plan.starts_chunk(s)) status = start_chunk(j, j.plan.chunks[static_cast<std::size_t>(step.chunk)]);
  if (status) {
    switch (step.kind) {
      case CoatStep::Kind::masks: {
        const CoatChunk& chunk = j.plan.chunks[static_cast<std::size_t>(step.chunk)];
        status = draw_masks(j, chunk.layers[static_cast<std::size_t>(step.layer)]);
        break;
      }
      case CoatStep::Kind::filter:
        status = filter_chunk(j, step.chunk, step.slice);
        break;
      case CoatStep::Kind::mipmaps: {
        mipmaps_.generate(*resources_->get(j.output_handle));
        j.clock.mark(VariationPass::mipmaps);
        j.spare.release_all();
        break;
      }
      case CoatStep::Kind::encode:
        status = encode_slice(j, step.slice);
        break;
    }
  }
  ++j.stats.steps;
  ++j.next_step;
  if (!status) j.fail();
  return status;
}

Status TextureVariator::encode_slice(VariationJob::State& j, int slice) const {
  const int size = j.plan.size;
  const CoatFormat format = config_.coat_format;
  if (slice == 0) {
    auto encoded = resources_->acquire(TargetKey{size, size, texture_format(format), true}, j.owner);
    if (!encoded) return encoded.error();
    j.encoded.add(*encoded);
    j.encoded_handle = *encoded;
  }
  const std::uint32_t source = resources_->get(j.output_handle)->texture;
  const std::uint32_t destination = resources_->get(j.encoded_handle)->texture;
  const int rows = (size + 3) / 4;
  const int first = rows * slice / j.encode_slices;
  const int end = rows * (slice + 1) / j.encode_slices;
  if (Status status = encoder_->encode_rows(source, 0, size, format, destination, 0, first, end - first);
      !status) {
    return status;
  }
  if (slice + 1 == j.encode_slices) {
    for (int level = 1; level < mip_levels(size); ++level) {
      if (Status status = encoder_->encode_level(source, level, size, format, destination, 0); !status)
        return status;
    }
    // The blocks are the coat now: the RGBA8 one goes back to the pool (the next coat's hit).
    j.output.release_all();
    j.output.add(j.encoded_handle);
    j.encoded.dismiss();
    j.output_handle = j.encoded_handle;
    j.encoded_handle = {};
  }
  j.clock.mark(VariationPass::encode);
  return Ok{};
}

std::uint32_t TextureVariator::image_texture(const VariationJob::State& j, ImageMaskRef ref) const {
  if (ref < j.plan.model_masks) return j.model->masks_[static_cast<std::size_t>(ref)].second.id();
  return j.folded[static_cast<std::size_t>(ref - j.plan.model_masks)];
}

Status TextureVariator::start_chunk(VariationJob::State& j, const CoatChunk& chunk) const {
  ResourceManager& resources = *resources_;
  j.masks.release_all();
  j.mask_targets.clear();
  j.folded.clear();
  for (const std::vector<int>& fold : chunk.folds) {
    std::vector<BlendInput> inputs;
    for (const int image : fold) inputs.push_back({image_texture(j, image), MaskRole::restrict});
    auto blended = blender_.blend(resources, inputs, j.plan.size, j.plan.size);
    if (!blended) return blended.error();
    j.masks.add(blended->target);
    j.folded.push_back(blended->texture);
    j.clock.mark(VariationPass::blend, blended->passes);
  }
  for (const PlannedTarget& planned : chunk.targets) {
    auto target =
        resources.acquire(TargetKey{j.plan.mask_size, j.plan.mask_size, TextureFormat::rgba8, false});
    if (!target) return target.error();
    j.masks.add(*target);
    j.mask_targets.push_back(*target);
    const RenderTarget& rt = *resources.get(*target);
    detail::bind_target(rt);
    detail::clear_bound_target();  // every mask starts empty
    if (planned.product_images.empty()) continue;
    std::vector<std::uint32_t> images;
    for (const ImageMaskRef ref : planned.product_images) images.push_back(image_texture(j, ref));
    if (Status made = blender_.multiply_into_channels(images, planned.product_uses, rt); !made) return made;
    j.clock.mark(VariationPass::blend);
  }
  return Ok{};
}

Status TextureVariator::draw_masks(VariationJob::State& j, const PlannedLayer& layer) const {
  ResourceManager& resources = *resources_;
  std::vector<std::uint32_t> images;
  for (const ImageMaskRef ref : layer.draw_restrict) images.push_back(image_texture(j, ref));
  auto shaded =
      procedural_.render_tiles(resources.get(j.mask_cache->positions)->texture,
                               *j.mask_cache->layout.mask_tiles, j.layers[layer.layer].procedural,
                               *resources.get(j.mask_targets[static_cast<std::size_t>(layer.channel / 4)]),
                               layer.channel % 4, images, layer.within);
  if (!shaded) return shaded.error();
  j.stats.procedural_texels += *shaded;
  j.clock.mark(VariationPass::procedural);
  return Ok{};
}

Status TextureVariator::filter_chunk(VariationJob::State& j, int c, int slice) const {
  ResourceManager& resources = *resources_;
  const CoatChunk& chunk = j.plan.chunks[static_cast<std::size_t>(c)];
  std::vector<FilterLayer> layers;
  for (const PlannedLayer& planned : chunk.layers) {
    FilterLayer& layer = layers.emplace_back();
    layer.lightness = planned.lightness;
    layer.saturation = planned.saturation;
    if (planned.channel >= 0) {
      layer.mask = resources.get(j.mask_targets[static_cast<std::size_t>(planned.channel / 4)])->texture;
      layer.channel = planned.channel % 4;
    } else if (planned.image_mask >= 0) {
      layer.mask = image_texture(j, planned.image_mask);
    }
    for (const ImageMaskRef ref : planned.restrict_by) layer.restrict_by.push_back(image_texture(j, ref));
    layer.tiles = planned.tiles ? &*planned.tiles : nullptr;
    layer.full = planned.full ? &*planned.full : nullptr;
  }
  // The draws alternate between the spare and the output so that the last lands in the output.
  const int remaining = static_cast<int>(j.plan.chunks.size()) - 1 - c;
  const RenderTarget& destination = *resources.get(remaining % 2 == 0 ? j.output_handle : j.spare_handle);
  const SizeLayout& layout = j.cache->layout;
  // Every chunk through the map, so the tiles of each are shaded with the layers they meet only
  // (the map dilates an earlier chunk's margin for nothing: the next reads the charts).
  const DilationMap* map = layout.dilation ? &*layout.dilation : nullptr;
  Status filtered = filter_.apply(resources.get(j.cache->positions)->texture, map, j.source, layers,
                                  destination, slice, chunk.filter_slices);
  if (!filtered) return filtered.error();
  j.clock.mark(VariationPass::filter, slice == 0 ? 1 : 0);  // one filter pass, however sliced
  if (slice + 1 < chunk.filter_slices) return Ok{};
  j.source = destination.texture;
  j.masks.release_all();
  j.mask_targets.clear();
  j.folded.clear();
  return Ok{};
}

}  // namespace herd::render
