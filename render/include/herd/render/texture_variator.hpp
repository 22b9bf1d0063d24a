#pragma once
// The TextureVariator (seed 4.2): one horse's texture from a prepared model and an ordered list
// of texture modifiers. It plans the coat on the CPU (coat_plan.hpp: which layers share a filter
// draw, which channel holds each mask, which tiles each mask and filter reaches) and runs the
// plan's steps, each a GL pass:
//   (a) a modifier's procedural masks, drawn from the position map over the tiles within their
//       bounds into a channel of a mask target (GL_MAX: their union), times its image masks,
//   (c) products of image masks (the TextureBlender) where a modifier has only those,
//   (d) the colour filters of a chunk of modifiers in one draw, each tile shaded with the
//       modifiers whose masks reach it, with (b) the seam dilation folded in through a
//       DilationMap (the last chunk's draw, which may be sliced into several steps),
//   (e) the mipmaps (MipmapPass),
//   (f) with a compressed coat format, the coat encoded into BC1 or BC7 (CoatEncoder; issue 18).
// Every target comes from the ResourceManager; intermediates go back as soon as they are
// consumed; the output (RGBA8, or the coat format's, full mip chain) is acquired assigned to the
// caller's owner id.
//
// generate() makes a texture at once. begin() returns the same work as a VariationJob whose
// step() runs one step of the plan, so a caller with a frame budget can spread a texture over
// several frames; the texels are the same bit for bit however the steps are spread.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/coat_encoder.hpp"
#include "herd/render/coat_plan.hpp"
#include "herd/render/colour_filter.hpp"
#include "herd/render/context.hpp"
#include "herd/render/dilation_pass.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/mipmap_pass.hpp"
#include "herd/render/procedural_pass.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_blender.hpp"
#include "herd/render/uv_mesh.hpp"
#include "herd/render/variation.hpp"

namespace herd::render {

/// Settings; zero means the default.
struct VariatorConfig {
  int texture_units = 0;  ///< units per blend/filter pass; 0 = GL_MAX_TEXTURE_IMAGE_UNITS
  /// Seam dilation margin in texels (the iterations of the iterative rule it replaces);
  /// 0 = default_dilation_iterations (8); negative = no dilation.
  int dilation_iterations = 0;
  /// Procedural masks at size / this (1, 2, 4; it must divide the coat's size); 0 = 1. Masks
  /// made smaller are sampled up: faster, with softer edges.
  int mask_downscale = 0;
  /// The last filter draw (through the dilation map) as this many steps of a VariationJob from
  /// begin(), each a share of the tiles; 0 = default_filter_slices. generate(), which runs
  /// every step at once, draws it in one (the slices' bookkeeping costs a parade coat about
  /// 0.8 ms on llvmpipe). The texels do not depend on it.
  int filter_slices = 0;
  /// What a coat is made into: RGBA8 (the output of every pass), or encoded after its mipmaps
  /// into a BC1 or BC7 target (TextureFormat::bc1, bc7; the RGBA8 coat goes back to the pool),
  /// as encode_slices more steps of a VariationJob.
  CoatFormat coat_format = CoatFormat::rgba8;
  /// The encoding as this many steps of a VariationJob from begin(), each a share of level 0's
  /// blocks (the last one the smaller levels too); 0 = default_encode_slices. generate() encodes
  /// in one. The blocks do not depend on it.
  int encode_slices = 0;
};

/// The edge of the flat coat TextureVariator::prepare() makes for a model with no base-colour texture.
inline constexpr int default_flat_coat_size = 1024;

/// The filter's slices when VariatorConfig::filter_slices is 0: the largest pass in thirds.
inline constexpr int default_filter_slices = 3;

/// The encoding's slices when VariatorConfig::encode_slices is 0.
inline constexpr int default_encode_slices = 3;

/// The passes, for timings.
enum class VariationPass : std::uint8_t { procedural, blend, filter, mipmaps, encode };
inline constexpr int variation_pass_count = 5;
/// "procedural", "blend", "filter", "mipmaps", "encode".
[[nodiscard]] std::string_view to_string(VariationPass pass);

/// What one generate() did; timing it waits for the GPU after every pass (glFinish).
struct VariationStats {
  std::array<double, variation_pass_count> milliseconds{};  ///< per pass, when timed
  std::array<int, variation_pass_count> draws{};            ///< render passes per kind
  std::size_t procedural_texels = 0;                        ///< texels shaded by pass (a)
  int steps = 0;  ///< VariationJob steps run (generate(): all of its job's)
};

/// A model uploaded once for any number of variations: its UV mesh, base texture and masks, and
/// per texture size its position map (a render target assigned to cache_owner), its tiles for the
/// masks and its dilation map. Must not outlive the ResourceManager of the variator that prepared it.
class PreparedModel {
 public:
  /// The owner id of the position maps a prepared model keeps in the resource manager.
  static constexpr OwnerId cache_owner = ~OwnerId{0};

  /// The mesh in UV space.
  [[nodiscard]] const UvMesh& mesh() const { return *mesh_; }
  /// The base texture's GL name and size.
  [[nodiscard]] std::uint32_t base_texture() const { return base_.id(); }
  [[nodiscard]] int base_width() const { return base_width_; }
  [[nodiscard]] int base_height() const { return base_height_; }
  /// The GL texture of the image mask `name`, 0 if the model has none by that name.
  [[nodiscard]] std::uint32_t mask_texture(std::string_view name) const;
  /// The names of the model's image masks.
  [[nodiscard]] std::vector<std::string> mask_names() const;

 private:
  friend class TextureVariator;
  friend class VariationJob;
  // The index of image mask `name` in masks_ (masks_.size() if there is none).
  [[nodiscard]] std::size_t mask_index(std::string_view name) const;
  std::unique_ptr<UvMesh> mesh_;
  gl::Texture base_;
  int base_width_ = 0;
  int base_height_ = 0;
  std::vector<std::pair<std::string, gl::Texture>> masks_;
  struct SizeCache {
    TargetHandle positions;  // rgba32f, xyz = bind-pose position, a = coverage
    SizeLayout layout;       // its tiles for the masks, its dilation map, its image masks' tiles, once needed
  };
  struct Cache {
    ResourceManager* resources = nullptr;
    std::map<int, SizeCache> sizes;  // by 2 · size + (1 if the positions are dilated)
    Cache() = default;
    Cache(const Cache&) = delete;
    Cache& operator=(const Cache&) = delete;
    ~Cache() {
      for (auto& entry : sizes) resources->release(entry.second.positions);
    }
  };
  std::unique_ptr<Cache> cache_;
};

class TextureVariator;

/// One texture in the making (TextureVariator::begin). It holds its targets (the output and the
/// intermediates of the pass under way) until it is finished and taken, fails, or is destroyed,
/// and releases what it still holds then. Between steps the caller may use the GL context for
/// anything else; each pass sets the state it needs. Movable, not copyable; the variator and the
/// prepared model must outlive it, and the GL context must be current whenever it is used.
class VariationJob {
 public:
  VariationJob(VariationJob&&) noexcept;
  VariationJob& operator=(VariationJob&&) noexcept;
  VariationJob(const VariationJob&) = delete;
  VariationJob& operator=(const VariationJob&) = delete;
  /// Releases every target the job still holds (the output too, unless taken).
  ~VariationJob();

  /// Runs the next pass. An Error (the job then holds nothing and is failed) when a target cannot
  /// be acquired or a pass fails; calling it on a finished or failed job is a contract violation.
  Status step();
  /// Whether no step is left: finished (take() gives the texture) or failed.
  [[nodiscard]] bool done() const;
  /// Whether a step failed.
  [[nodiscard]] bool failed() const;
  /// Steps run so far, and in all (fixed when the job begins).
  [[nodiscard]] int steps_done() const;
  [[nodiscard]] int steps_total() const;
  /// The finished texture, assigned to the job's owner: the caller releases it through the
  /// ResourceManager. Once, after the last step; a zero handle before that or after a failure.
  [[nodiscard]] TargetHandle take();
  /// What the steps so far did (timed per pass when begun with `timed`).
  [[nodiscard]] const VariationStats& stats() const;

 private:
  friend class TextureVariator;
  struct State;
  explicit VariationJob(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// Generates variation textures. Needs the GL context current for its whole life, on one thread;
/// `resources` must outlive it.
class TextureVariator {
 public:
  /// Compiles the passes. An Error when config.texture_units exceeds the GPU's
  /// (info.max_texture_image_units) or is below 2, or a shader fails to build.
  [[nodiscard]] static Result<TextureVariator> create(ResourceManager& resources, const ContextInfo& info,
                                                      const VariatorConfig& config = {});

  /// Uploads a model's UV mesh, base-colour texture (anim::base_coat_image(): for a model with
  /// none, the flat coat of its colours at default_flat_coat_size², unless anim::bake_flat_coat()
  /// gave it one of another size) and image masks. An Error naming the part for a mesh without
  /// UVs or an empty mask.
  [[nodiscard]] Result<PreparedModel> prepare(const anim::Model& model) const;

  /// Checks a variation against a prepared model without rendering (unknown mask names, bad
  /// parameters); generate() runs it first.
  [[nodiscard]] Status validate(const PreparedModel& model, const TextureVariation& variation) const;

  /// Renders one texture of `size` × `size` for `owner` (non-zero), in config().coat_format.
  /// Returns the output target,
  /// assigned to `owner`; release it through the ResourceManager. With `stats`, fills it in, and
  /// with `timed` also waits for the GPU after each pass to time it. An Error (and nothing left
  /// acquired) for a zero or too large size, owner 0, or a variation validate() rejects.
  [[nodiscard]] Result<TargetHandle> generate(const PreparedModel& model, const TextureVariation& variation,
                                              int size, OwnerId owner, VariationStats* stats = nullptr,
                                              bool timed = false) const;

  /// generate() over `source` in place of the model's base texture: an RGBA8 texture (a coat this
  /// variator made for the same model, say; read as the base is, fetched at `size`, else sampled),
  /// which the modifiers then vary further. A tool that layers its own modifiers over a recipe's
  /// coat makes the recipe's part once (herd studio). An Error as generate()'s, or for a source
  /// of another format.
  [[nodiscard]] Result<TargetHandle> generate_over(const PreparedModel& model, std::uint32_t source,
                                                   const TextureVariation& variation, int size, OwnerId owner) const;

  /// The same texture as generate() as a job of steps (see VariationJob). Checks everything
  /// generate() checks, makes the size's caches on first use and acquires the output now, so the
  /// steps fail only when a later target cannot be had. With `timed`, each pass is timed in the
  /// job's stats (waiting for the GPU at the start and end of each step).
  [[nodiscard]] Result<VariationJob> begin(const PreparedModel& model, const TextureVariation& variation,
                                           int size, OwnerId owner, bool timed = false) const;

  /// The mask one modifier paints through, for showing it (herd studio): the union of its
  /// procedural textures times its image masks (at most ProceduralPass::max_restricts), at full
  /// size, in an R8 target of `size`² for `owner` (release it through the ResourceManager). An
  /// Error for what generate() refuses, or a modifier without procedural textures.
  [[nodiscard]] Result<TargetHandle> mask(const PreparedModel& model, const TextureModifier& modifier, int size,
                                          OwnerId owner) const;

  /// Colour filter programs compiled so far (llvmpipe keeps about a megabyte of code for each):
  /// one per number of modifiers a tile meets and how their masks are read (and variant).
  [[nodiscard]] std::size_t filter_programs() const { return filter_.programs_built(); }

  /// The settings with defaults filled in.
  [[nodiscard]] const VariatorConfig& config() const { return config_; }

 private:
  friend class VariationJob;
  TextureVariator(ResourceManager& resources, ProceduralPass procedural, PositionMapPass positions,
                  TextureBlender blender, ColourFilterPass filter, DilationPass dilation, MipmapPass mipmaps,
                  std::optional<CoatEncoder> encoder, VariatorConfig config, int max_texture_size)
      : resources_(&resources),
        procedural_(std::move(procedural)),
        positions_(std::move(positions)),
        blender_(std::move(blender)),
        filter_(std::move(filter)),
        dilation_(std::move(dilation)),
        mipmaps_(std::move(mipmaps)),
        encoder_(std::move(encoder)),
        config_(config),
        max_texture_size_(max_texture_size) {}

  // Every step of `job` (generate, generate_over), its stats into `stats` when given.
  static Result<TargetHandle> run_to_end(Result<VariationJob> job, VariationStats* stats = nullptr);
  // The checks of a size and an owner that generate(), begin() and mask() share.
  [[nodiscard]] Status check_output(int size, OwnerId owner) const;
  // begin() with the dilating filter draw in `filter_slices` steps and the encoding in `encode_slices`,
  // varying `source` (0: the model's base texture).
  Result<VariationJob> start(const PreparedModel& model, const TextureVariation& variation, int size,
                             OwnerId owner, bool timed, int filter_slices, int encode_slices,
                             std::uint32_t source = 0) const;
  // One step of `job` (VariationJob::step).
  Status advance(VariationJob::State& job) const;
  // A chunk's first step: its folded image masks and its mask targets, cleared, with the
  // products of image masks made.
  Status start_chunk(VariationJob::State& job, const CoatChunk& chunk) const;
  // One layer's procedural masks, into its channel.
  Status draw_masks(VariationJob::State& job, const PlannedLayer& layer) const;
  // A slice of a chunk's filter draw.
  Status filter_chunk(VariationJob::State& job, int chunk, int slice) const;
  // A slice of the encoding; the last one hands the job's output over to the encoded coat.
  Status encode_slice(VariationJob::State& job, int slice) const;
  // The GL texture of an image mask as a plan names it.
  [[nodiscard]] std::uint32_t image_texture(const VariationJob::State& job, ImageMaskRef ref) const;

  // The position map of `size`, made on first use, with (when asked) its dilation map (and where
  // the image masks are non-zero and full on its tiles) and its tiles for the masks; `dilated`:
  // positions extrapolated past the charts (for masks sampled at a smaller size).
  Result<const PreparedModel::SizeCache*> size_cache(const PreparedModel& model, int size, bool dilation_map,
                                                     bool mask_tiles, bool dilated) const;

  ResourceManager* resources_;
  ProceduralPass procedural_;
  PositionMapPass positions_;
  TextureBlender blender_;
  ColourFilterPass filter_;
  DilationPass dilation_;
  MipmapPass mipmaps_;
  std::optional<CoatEncoder> encoder_;  // with a compressed coat format
  VariatorConfig config_;
  int max_texture_size_ = 0;
};

}  // namespace herd::render
