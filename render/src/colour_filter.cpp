#include "herd/render/colour_filter.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "herd/render/shader.hpp"
#include "pass_gl.hpp"

namespace herd::render {

glm::vec3 rgb_to_hsv(glm::vec3 c) {
  const float hi = std::max(c.r, std::max(c.g, c.b));
  const float lo = std::min(c.r, std::min(c.g, c.b));
  const float delta = hi - lo;
  float h = 0.0f;
  if (delta > 0.0f) {
    if (hi == c.r) {
      h = (c.g - c.b) / delta;
      if (h < 0.0f) h += 6.0f;
    } else if (hi == c.g) {
      h = (c.b - c.r) / delta + 2.0f;
    } else {
      h = (c.r - c.g) / delta + 4.0f;
    }
    h /= 6.0f;
  }
  const float s = hi > 0.0f ? delta / hi : 0.0f;
  return {h, s, hi};
}

glm::vec3 hsv_to_rgb(glm::vec3 hsv) {
  glm::vec3 k;
  const glm::vec3 shift{1.0f, 2.0f / 3.0f, 1.0f / 3.0f};
  for (int i = 0; i < 3; ++i) {
    const float x = hsv.x + shift[i];
    const float f = x - std::floor(x);
    k[i] = std::clamp(std::abs(f * 6.0f - 3.0f) - 1.0f, 0.0f, 1.0f);
  }
  return hsv.z * (glm::vec3(1.0f) + (k - glm::vec3(1.0f)) * hsv.y);
}

glm::vec3 colour_filter(glm::vec3 rgb, float lightness, float saturation) {
  const float brightness = 0.25f * lightness;
  const float contrast = 0.40f * lightness + 1.0f;
  const glm::vec3 bc = glm::clamp((rgb - 0.5f) * contrast + 0.5f + brightness, 0.0f, 1.0f);
  glm::vec3 hsv = rgb_to_hsv(bc);
  hsv.y = std::clamp(hsv.y + saturation, 0.0f, 1.0f);
  return glm::clamp(hsv_to_rgb(hsv), 0.0f, 1.0f);
}

glm::vec3 colour_filter_masked(glm::vec3 rgb, float lightness, float saturation, float mask) {
  return glm::mix(rgb, colour_filter(rgb, lightness, saturation), mask);
}

Result<ColourFilterPass> ColourFilterPass::create(int texture_units) {
  if (texture_units < 3) {
    return Error{"colour filter: texture units: " + std::to_string(texture_units) + " (needs at least 3)"};
  }
  ColourFilterPass pass;
  pass.layers_per_pass_ = std::min(max_layers, texture_units - 2);
  pass.mask_units_ = texture_units - 2;
  pass.empty_ = gl::create_vertex_array();
  pass.quad_buffer_ = gl::create_buffer();
  pass.quad_array_ = detail::quad_vertex_array(pass.quad_buffer_);
  // Variants are built on first use; building the default now makes a broken shader show here.
  auto probe = build_program({"pass_quad_uv.vert.glsl", "colour_filter.frag.glsl"}, "#define HERD_FILTER\n");
  if (!probe) return probe.error();
  return pass;
}

std::size_t mask_units_of(std::span<const FilterLayer> layers) {
  std::size_t units = layers.size();
  for (const FilterLayer& layer : layers) units += layer.restrict_by.size();
  return units;
}

namespace {

// How one draw reads its source and masks: its program's key (after the variant's letter) and
// defines, and the textures it binds at units 2, 3, ...
struct Reads {
  std::string key;
  std::string defines;
  std::vector<std::uint32_t> textures;
  [[nodiscard]] int mask_units() const {
    return std::max(ColourFilterPass::max_layers, static_cast<int>(textures.size()));
  }
};

// The number of layers a program applies (filter_parameters.glsl), at least 1: its key already
// tells it, a letter or a bracket per layer.
std::string layer_count_define(std::size_t layers) {
  return "#define HERD_FILTER_LAYER_COUNT " + std::to_string(std::max<std::size_t>(layers, 1)) + "\n";
}

// The source: fetched (F) when it has the target's size, else sampled (S).
Reads source_reads(std::uint32_t source, const RenderTarget& target) {
  Reads r;
  const bool fetch = detail::same_size(source, target);
  r.key += fetch ? 'F' : 'S';
  r.defines += fetch ? "#define HERD_SOURCE texelFetch(u_source, texel, 0)\n"
                     : "#define HERD_SOURCE texture(u_source, uv)\n";
  r.defines += "#define HERD_COVERAGE texelFetch(u_coverage, texel, 0).a\n";
  return r;
}

// A texture's texel as a filter draw reads it: fetched when it has the target's size, else
// sampled at the texel's uv.
std::string read_at_texel(const std::string& unit, bool fetch) {
  return fetch ? "texelFetch(u_masks[" + unit + "], texel, 0)" : "texture(u_masks[" + unit + "], uv)";
}

// apply(): 'C', then per layer its mask's read: F (fetched) or S (sampled) at `texel`, or
// 1 (none, or full where drawn), then f or s per image mask it is multiplied by. Layer i's
// texture is at unit 2 + i, its channel picked by the one-hot f_select[i]; the image masks'
// units follow the layers', in order.
void add_layer_reads(std::span<const FilterLayer> layers, const RenderTarget& target, Reads& r) {
  r.key += 'C';
  r.defines += "#define HERD_SELECT\n";
  for (const FilterLayer& layer : layers) r.textures.push_back(layer.mask);
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const std::string n = std::to_string(i);
    // No mask to read: 1 from a flat input, not a literal the compiler would fold into the mix(),
    // so the layer's arithmetic stays that of a mask read as 1.
    std::string value = "f_select[" + n + "].x";
    if (layers[i].mask == 0) {
      r.key += '1';
    } else {
      const bool fetch = detail::same_size(layers[i].mask, target);
      r.key += fetch ? 'F' : 'S';
      value = "dot(" + read_at_texel(n, fetch) + ", f_select[" + n + "])";
      for (std::uint32_t image : layers[i].restrict_by) {
        const bool fetch_image = detail::same_size(image, target);
        r.key += fetch_image ? 'f' : 's';
        value = "(" + value + " * " + read_at_texel(std::to_string(r.textures.size()), fetch_image) + ".r)";
        r.textures.push_back(image);
      }
      if (!layers[i].restrict_by.empty()) value = "herd_r8" + value;
    }
    r.defines += "#define HERD_MASK_" + n + " " + value + "\n";
  }
  r.defines += layer_count_define(layers.size());
}

// The uniforms of one draw's layers: the filter folded into c·contrast + offset, and for packed
// masks the channel to pick.
class LayerUniforms {
 public:
  void add(float lightness, float saturation, int channel = -1) {
    assert(count_ < ColourFilterPass::max_layers && "ColourFilterPass: too many layers");
    const float brightness = 0.25f * lightness;
    contrast_[count_] = 0.40f * lightness + 1.0f;
    offset_[count_] = 0.5f + brightness - 0.5f * contrast_[count_];
    saturation_[count_] = saturation;
    if (channel >= 0) select_[count_][channel] = 1.0f;
    ++count_;
  }
  // Sets them on `program` and makes it current.
  void use(const gl::Program& program) const {
    constexpr int n = ColourFilterPass::max_layers;
    const GLuint p = program.id();
    glProgramUniform1fv(p, detail::uniform_location(program, "u_contrast"), n, contrast_.data());
    glProgramUniform1fv(p, detail::uniform_location(program, "u_offset"), n, offset_.data());
    glProgramUniform1fv(p, detail::uniform_location(program, "u_saturation"), n, saturation_.data());
    glProgramUniform4fv(p, detail::uniform_location(program, "u_select"), n, &select_[0].x);
    glUseProgram(p);
  }

 private:
  std::array<float, ColourFilterPass::max_layers> contrast_{};
  std::array<float, ColourFilterPass::max_layers> offset_{};
  std::array<float, ColourFilterPass::max_layers> saturation_{};
  std::array<glm::vec4, ColourFilterPass::max_layers> select_{};
  int count_ = 0;
};

LayerUniforms layer_uniforms(std::span<const FilterLayer> layers) {
  LayerUniforms u;
  for (const FilterLayer& layer : layers)
    u.add(layer.lightness, layer.saturation, layer.mask != 0 ? layer.channel : 0);
  return u;
}

void bind_masks(std::span<const std::uint32_t> textures) {
  for (std::size_t k = 0; k < textures.size(); ++k)
    glBindTextureUnit(static_cast<GLuint>(k + 2), textures[k]);
}

}  // namespace

namespace {

// A tile draw's code: bit 31 set for the map's variant, bit i for layer i, bit full_bit + i when
// layer i's mask is full there.
constexpr std::uint32_t through_map = 1u << 31;
constexpr int full_bit = 15;

// Planning of one apply() through a map (CPU only): slice `slice` of the live tiles, grouped by
// the draw each needs, as rectangles. Each live tile gets the layers it meets, and reads no mask
// where a layer's is full: an interior tile reads its own texels, the others read through the
// map up to its margin away. Margin-only tiles are gathered from the target after the rest (in
// the last slice), so they are in no group.
std::map<std::uint32_t, TileRects> tile_draws(const DilationMap& dilation,
                                              std::span<const FilterLayer> layers, int slice, int slices) {
  assert(layers.size() <= 15 && "ColourFilterPass: a tile's draw is coded in 32 bits");
  const int reach = (dilation.margin() + DilationMap::tile_size - 1) / DilationMap::tile_size;
  std::vector<TileSet> near(layers.size());       // the tiles reaching a layer's, through the map
  std::vector<TileSet> near_full(layers.size());  // the tiles reaching only its full ones
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (layers[i].tiles != nullptr) near[i] = layers[i].tiles->grown(reach);
    if (layers[i].full != nullptr) near_full[i] = layers[i].full->shrunk(reach);
  }
  using Kind = DilationMap::TileKind;
  const bool gather = dilation.live_tiles(Kind::margin) > 0;
  const auto filtered = [&](int tx, int ty) {
    return dilation.live(tx, ty) && (!gather || dilation.kind(tx, ty) != Kind::margin);
  };
  const auto draw_of = [&](int tx, int ty) {
    const bool interior = dilation.kind(tx, ty) == Kind::interior;
    std::uint32_t code = interior ? 0u : through_map;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const bool meets = layers[i].tiles == nullptr ||
                         (interior ? layers[i].tiles->contains(tx, ty) : near[i].contains(tx, ty));
      const bool full = layers[i].full != nullptr &&
                        (interior ? layers[i].full->contains(tx, ty) : near_full[i].contains(tx, ty));
      if (meets) code |= 1u << i;
      if (meets && full) code |= 1u << (full_bit + i);
    }
    return code;
  };
  std::size_t tiles = 0;
  for (int ty = 0; ty < dilation.tiles_y(); ++ty) {
    for (int tx = 0; tx < dilation.tiles_x(); ++tx) tiles += filtered(tx, ty) ? 1 : 0;
  }
  const std::size_t first = tiles * static_cast<std::size_t>(slice) / static_cast<std::size_t>(slices);
  const std::size_t last = tiles * static_cast<std::size_t>(slice + 1) / static_cast<std::size_t>(slices);
  // This slice's tiles by draw, as rectangles.
  std::map<std::uint32_t, TileRects> rects;
  std::size_t index = 0;
  for_each_run(
      dilation.tiles_x(), dilation.tiles_y(),
      [&](int tx, int ty) -> std::optional<std::uint32_t> {
        if (!filtered(tx, ty)) return std::nullopt;
        const bool mine = index >= first && index < last;
        ++index;
        return mine ? std::optional(draw_of(tx, ty)) : std::nullopt;
      },
      [&](int ty, int tx0, int tx1, std::uint32_t code) {
        rects.try_emplace(code, dilation.width(), dilation.height(), DilationMap::tile_size)
            .first->second.add_run(ty, tx0, tx1);
      });
  return rects;
}

}  // namespace

Result<const gl::Program*> ColourFilterPass::program(char variant, const std::string& key,
                                                     const std::string& defines, int mask_units) const {
  const std::string full_key = variant == 'G' ? std::string("G") : variant + key;
  auto found = programs_.find(full_key);
  if (found != programs_.end()) return &found->second;
  std::string all_defines;
  if (variant == 'D') all_defines = "#define HERD_DILATE\n";
  if (variant == 'I') all_defines = "#define HERD_INTERIOR\n";
  if (variant == 'G') {
    all_defines = "#define HERD_GATHER\n";
  } else {
    all_defines +=
        defines + "#define HERD_MASK_UNITS " + std::to_string(mask_units) + "\n#define HERD_FILTER\n";
  }
  const std::string_view vertex = variant == 'S' ? "pass_quad_uv.vert.glsl" : "tile_quad_uv.vert.glsl";
  auto built = build_program({vertex, "colour_filter.frag.glsl"}, all_defines);
  if (!built) return built.error();
  const GLuint p = built->id();
  glProgramUniform1i(p, detail::uniform_location(*built, "u_source"), 0);
  glProgramUniform1i(p, detail::uniform_location(*built, "u_coverage"), 1);
  glProgramUniform1i(p, detail::uniform_location(*built, "u_dilation"), 1);
  for (int i = 0; i < mask_units; ++i) {
    glProgramUniform1i(p, detail::uniform_location(*built, "u_masks[" + std::to_string(i) + "]"), i + 2);
  }
  return &programs_.emplace(full_key, std::move(built).value()).first->second;
}

void ColourFilterPass::begin_draw(const RenderTarget& target, std::uint32_t source,
                                  std::uint32_t coverage_or_map, bool clear) const {
  detail::bind_target(target);
  if (clear) detail::clear_bound_target();
  glBindTextureUnit(0, source);
  glBindTextureUnit(1, coverage_or_map);
}

namespace {

// Unbinds the units a draw used (source, coverage or map, masks).
void end_draw(int mask_units) {
  glUseProgram(0);
  glBindVertexArray(0);
  for (int k = 0; k < mask_units + 2; ++k) glBindTextureUnit(static_cast<GLuint>(k), 0);
}

}  // namespace

Status ColourFilterPass::apply(std::uint32_t coverage, const DilationMap* dilation, std::uint32_t source,
                               std::span<const FilterLayer> layers, const RenderTarget& target, int slice,
                               int slices) const {
  assert(static_cast<int>(layers.size()) <= layers_per_pass_ && "ColourFilterPass::apply: too many layers");
  assert(slices >= 1 && slice >= 0 && slice < slices && "ColourFilterPass::apply: no such slice");
  assert(static_cast<int>(mask_units_of(layers)) <= mask_units_ &&
         "ColourFilterPass::apply: more textures than units");
  assert((slices == 1 || dilation != nullptr) && "ColourFilterPass::apply: slices need a map");
  for (const FilterLayer& layer : layers) {
    assert(layer.channel >= 0 && layer.channel < 4 && "ColourFilterPass::apply: a channel outside 0..3");
    assert((layer.restrict_by.empty() || layer.mask != 0) &&
           "ColourFilterPass::apply: image masks without a mask");
    assert((layer.tiles == nullptr || dilation == nullptr ||
            (layer.tiles->tile() == DilationMap::tile_size && layer.tiles->width() == dilation->width() &&
             layer.tiles->height() == dilation->height())) &&
           "ColourFilterPass::apply: tiles of another grid than the dilation map's");
    (void)layer;
  }
  assert((dilation == nullptr || (dilation->texture() != 0 && dilation->width() == target.key.width &&
                                  dilation->height() == target.key.height)) &&
         "ColourFilterPass: the dilation map must be a GPU map of the target's size");
  const Reads base = source_reads(source, target);
  if (dilation == nullptr) {
    // Every layer everywhere, full-screen.
    Reads reads = base;
    add_layer_reads(layers, target, reads);
    auto built = program('S', reads.key, reads.defines, reads.mask_units());
    if (!built) return built.error();
    begin_draw(target, source, coverage, false);
    bind_masks(reads.textures);
    layer_uniforms(layers).use(**built);
    glBindVertexArray(empty_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    end_draw(reads.mask_units());
    return Ok{};
  }

  using Kind = DilationMap::TileKind;
  const std::map<std::uint32_t, TileRects> rects = tile_draws(*dilation, layers, slice, slices);
  // Every program first: a build error leaves the target untouched.
  struct Draw {
    const gl::Program* program;
    Reads reads;
    LayerUniforms uniforms;
    GLint first;  // vertex
    GLsizei count;
  };
  std::vector<Draw> draws;
  std::vector<glm::vec2> quads;
  for (const auto& [code, group] : rects) {
    std::vector<FilterLayer> met;
    for (std::size_t i = 0; i < layers.size(); ++i) {
      if ((code & (1u << i)) == 0) continue;
      met.push_back(layers[i]);
      if ((code & (1u << (full_bit + i))) != 0) {  // 1 everywhere it reads
        met.back().mask = 0;
        met.back().restrict_by.clear();
      }
    }
    Reads reads = base;
    add_layer_reads(met, target, reads);
    auto built = program((code & through_map) != 0 ? 'D' : 'I', reads.key, reads.defines, reads.mask_units());
    if (!built) return built.error();
    const auto first_vertex = static_cast<GLint>(quads.size());
    detail::append_quads(quads, group.rects(), target.key.width, target.key.height);
    draws.push_back({*built, std::move(reads), layer_uniforms(met), first_vertex,
                     static_cast<GLsizei>(quads.size()) - first_vertex});
  }
  const bool gather_now = dilation->live_tiles(Kind::margin) > 0 && slice + 1 == slices;
  const gl::Program* gather_program = nullptr;
  if (gather_now) {
    auto built = program('G', "", "", 0);
    if (!built) return built.error();
    gather_program = *built;
  }

  begin_draw(target, source, dilation->texture(), slice == 0);
  int units = 0;
  detail::stream_quads(quad_buffer_, quads);
  glBindVertexArray(quad_array_.id());
  for (const Draw& d : draws) {
    bind_masks(d.reads.textures);
    units = std::max(units, static_cast<int>(d.reads.textures.size()));
    d.uniforms.use(*d.program);
    glDrawArrays(GL_TRIANGLES, d.first, d.count);
  }
  if (gather_now) {
    // Margin-only tiles copy texels the draws above (and earlier slices) wrote: read back after
    // a barrier.
    glTextureBarrier();
    glBindTextureUnit(0, target.texture);
    glUseProgram(gather_program->id());
    dilation->draw_live_tiles(Kind::margin);
  }
  end_draw(units);
  return Ok{};
}

}  // namespace herd::render
