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
  // Variants are built on first use; building the default now makes a broken shader show here.
  auto probe = build_program({"pass_quad_uv.vert.glsl", "colour_filter.frag.glsl"});
  if (!probe) return probe.error();
  return pass;
}

namespace {

std::vector<FusedFilterLayer> as_fused(std::span<const FilterLayer> layers) {
  std::vector<FusedFilterLayer> fused;
  for (const FilterLayer& layer : layers) {
    FusedFilterLayer f{layer.lightness, layer.saturation, {}};
    if (layer.mask_texture != 0) f.masks.push_back({layer.mask_texture, MaskRole::unite});
    fused.push_back(std::move(f));
  }
  return fused;
}

}  // namespace

Status ColourFilterPass::apply(const UvMesh& mesh, std::uint32_t source, std::span<const FilterLayer> layers,
                               const RenderTarget& target) const {
  return draw(&mesh, 0, nullptr, source, as_fused(layers), target);
}

Status ColourFilterPass::apply_full_screen(std::uint32_t coverage, std::uint32_t source,
                                           std::span<const FilterLayer> layers, const RenderTarget& target) const {
  return draw(nullptr, coverage, nullptr, source, as_fused(layers), target);
}

Status ColourFilterPass::apply_fused(std::uint32_t coverage, const DilationMap* dilation, std::uint32_t source,
                                     std::span<const FusedFilterLayer> layers, const RenderTarget& target, int slice,
                                     int slices) const {
  assert(slices >= 1 && slice >= 0 && slice < slices && "ColourFilterPass::apply_fused: no such slice");
  assert((slices == 1 || can_slice(dilation)) && "ColourFilterPass::apply_fused: slices need a map and split tiles");
  return draw(nullptr, coverage, dilation, source, layers, target, slice, slices);
}

namespace detail {
struct PackedImages {
  std::span<const std::uint32_t> images;
  std::array<glm::vec4, ColourFilterPass::max_layers> select{};  // one-hot over images, per layer
  std::array<float, ColourFilterPass::max_layers> only{};        // 1: the layer's mask is its image
};
}  // namespace detail

Status ColourFilterPass::apply_packed(std::uint32_t coverage, const DilationMap* dilation, std::uint32_t source,
                                      std::span<const PackedFilterLayer> layers,
                                      std::span<const std::uint32_t> masks, std::span<const std::uint32_t> images,
                                      const RenderTarget& target, int slice, int slices) const {
  assert(masks.size() == (layers.size() + 3) / 4 && masks.size() <= 2 &&
         "ColourFilterPass::apply_packed: one mask texture per four layers");
  assert(images.size() <= static_cast<std::size_t>(max_packed_images) &&
         "ColourFilterPass::apply_packed: too many image masks");
  assert(slices >= 1 && slice >= 0 && slice < slices && "ColourFilterPass::apply_packed: no such slice");
  assert((slices == 1 || can_slice(dilation)) && "ColourFilterPass::apply_packed: slices need a map and split tiles");
  std::vector<FusedFilterLayer> plain;
  detail::PackedImages picks;
  picks.images = images;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    plain.push_back({layers[i].lightness, layers[i].saturation, {}});
    assert(layers[i].image < static_cast<int>(images.size()) && "ColourFilterPass::apply_packed: no such image mask");
    if (layers[i].image >= 0) {
      picks.select[i][layers[i].image] = 1.0f;
      picks.only[i] = 1.0f;
    }
  }
  return draw(nullptr, coverage, dilation, source, plain, target, slice, slices, masks, &picks);
}

namespace {

// How one draw reads its masks: its part of the program key and of the defines, and the
// textures it binds at units 2, 3, ...
struct MaskReads {
  std::string key;
  std::string defines;
  std::vector<std::uint32_t> textures;
};

// apply_packed(): 'P', the number of layers, F/S per mask texture, 'i', F/S per image mask.
MaskReads packed_reads(std::size_t layers, std::span<const std::uint32_t> packed, const detail::PackedImages* picks,
                       const RenderTarget& target) {
  MaskReads r;
  r.key += 'P' + std::to_string(layers);
  for (std::size_t k = 0; k < packed.size(); ++k) {
    const std::string unit = std::to_string(k);
    const bool fetch = detail::same_size(packed[k], target);
    r.key += fetch ? 'F' : 'S';
    r.defines += "#define HERD_PACKED_" + unit + " " +
               (fetch ? "texelFetch(u_masks[" + unit + "], texel, 0)\n" : "texture(u_masks[" + unit + "], uv)\n");
    r.textures.push_back(packed[k]);
  }
  const std::size_t images = picks != nullptr ? picks->images.size() : 0;
  r.key += 'i';
  for (std::size_t k = 0; k < images; ++k) {
    const std::string unit = std::to_string(r.textures.size());
    const bool fetch = detail::same_size(picks->images[k], target);
    r.key += fetch ? 'F' : 'S';
    r.defines += "#define HERD_PACKED_IMAGE_" + std::to_string(k) + " " +
               (fetch ? "texelFetch(u_masks[" + unit + "], texel, 0).r\n" : "texture(u_masks[" + unit + "], uv).r\n");
    r.textures.push_back(picks->images[k]);
  }
  for (std::size_t i = 0; i < layers; ++i) {
    const std::string n = std::to_string(i);
    const std::string channel = "packed" + std::to_string(i / 4) + "." + "rgba"[i % 4];
    r.defines += "#define HERD_MASK_" + n + " " +
               (images == 0 ? channel
                            : "mix(" + channel + ", HERD_PICK_IMAGE(" + n + "), u_image_only[" + n + "])") +
               "\n";
  }
  return r;
}

// apply_fused(): per layer its masks (unit, fetch or sample, role; 's' for a channel of the
// source) between brackets.
MaskReads fused_reads(std::span<const FusedFilterLayer> layers, std::uint32_t source, const RenderTarget& target) {
  MaskReads r;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const std::string n = std::to_string(i);
    // Unite inputs first, as the blender orders them.
    std::vector<BlendInput> ordered(layers[i].masks.begin(), layers[i].masks.end());
    std::stable_partition(ordered.begin(), ordered.end(), [](const BlendInput& m) { return m.role == MaskRole::unite; });
    std::string value = "1.0";
    r.key += '[';
    for (std::size_t k = 0; k < ordered.size(); ++k) {
      assert(ordered[k].texture != 0 && "ColourFilterPass: a mask without a texture");
      assert(ordered[k].channel >= 0 && ordered[k].channel < 4 && "ColourFilterPass: a mask channel outside 0..3");
      const char channel = "rgba"[ordered[k].channel];
      const bool unite = ordered[k].role == MaskRole::unite;
      std::string read;
      if (ordered[k].texture == source) {
        // A mask in a channel of the source (its alpha, say): read with the source, no fetch.
        read = std::string("source.") + channel;
        r.key += std::string("s") + channel + (unite ? "u" : "r");
      } else {
        const std::string unit = std::to_string(detail::index_or_add(r.textures, ordered[k].texture));
        const bool fetch = detail::same_size(ordered[k].texture, target);
        read = (fetch ? "texelFetch(u_masks[" + unit + "], texel, 0)." : "texture(u_masks[" + unit + "], uv).") +
               std::string(1, channel);
        r.key += unit + (fetch ? "F" : "S") + channel + (unite ? "u" : "r");
      }
      value = k == 0 ? read : (unite ? "max(" + value + ", " + read + ")" : "(" + value + " * " + read + ")");
    }
    if (ordered.size() >= 2) value = "herd_r8(" + value + ")";
    r.key += ']';
    r.defines += "#define HERD_MASK_" + n + " " + value + "\n";
  }
  return r;
}

}  // namespace

Status ColourFilterPass::draw(const UvMesh* mesh, std::uint32_t coverage, const DilationMap* dilation,
                              std::uint32_t source, std::span<const FusedFilterLayer> layers,
                              const RenderTarget& target, int slice, int slices,
                              std::span<const std::uint32_t> packed, const detail::PackedImages* picks) const {
  assert(static_cast<int>(layers.size()) <= layers_per_pass_ && "ColourFilterPass: too many layers");
  assert((dilation == nullptr || (mesh == nullptr && dilation->texture() != 0 &&
                                  dilation->width() == target.key.width && dilation->height() == target.key.height)) &&
         "ColourFilterPass: the dilation map must be a GPU map of the target's size, full-screen");
  // The variant key: the variant's letter (program_of below), the source's F/S, then how the
  // masks are read.
  std::string key;
  std::string defines;
  const bool fetch_source = detail::same_size(source, target);
  key += fetch_source ? 'F' : 'S';
  defines += fetch_source ? "#define HERD_SOURCE texelFetch(u_source, texel, 0)\n"
                          : "#define HERD_SOURCE texture(u_source, uv)\n";
  defines += mesh != nullptr ? "#define HERD_COVERAGE 1.0\n" : "#define HERD_COVERAGE texelFetch(u_coverage, texel, 0).a\n";
  const MaskReads reads = !packed.empty() || layers.empty() ? packed_reads(layers.size(), packed, picks, target)
                                                            : fused_reads(layers, source, target);
  key += reads.key;
  defines += reads.defines;
  const std::vector<std::uint32_t>& textures = reads.textures;
  assert(static_cast<int>(textures.size()) <= mask_units_ && "ColourFilterPass: more mask textures than units");
  const int mask_units = std::max(max_layers, static_cast<int>(textures.size()));
  defines += "#define HERD_MASK_UNITS " + std::to_string(mask_units) + "\n";
  // The program of one variant ('M' mesh, 'S' screen, 'D' dilated through the map, 'I' interior
  // tiles, 'G' margin gather, which reads no mask), built on first use.
  const auto program_of = [&](char variant) -> Result<const gl::Program*> {
    const std::string full_key = variant == 'G' ? std::string("G") : variant + key;
    auto found = programs_.find(full_key);
    if (found != programs_.end()) return &found->second;
    std::string variant_defines;
    if (variant == 'D') variant_defines = "#define HERD_DILATE\n";
    if (variant == 'I') variant_defines = "#define HERD_INTERIOR\n";
    if (variant == 'G') variant_defines = "#define HERD_GATHER\n";
    const std::string_view vertex = variant == 'M' ? "uv_mesh.vert.glsl"
                                    : variant == 'S' ? "pass_quad_uv.vert.glsl"
                                                     : "tile_quad_uv.vert.glsl";
    auto built = build_program({vertex, "colour_filter.frag.glsl"}, variant_defines + (variant == 'G' ? "" : defines));
    if (!built) return built.error();
    const GLuint p = built->id();
    glProgramUniform1i(p, detail::uniform_location(*built, "u_source"), 0);
    glProgramUniform1i(p, detail::uniform_location(*built, "u_coverage"), 1);
    glProgramUniform1i(p, detail::uniform_location(*built, "u_dilation"), 1);
    for (int i = 0; i < mask_units; ++i) {
      glProgramUniform1i(p, detail::uniform_location(*built, "u_masks[" + std::to_string(i) + "]"), i + 2);
    }
    return &programs_.emplace(full_key, std::move(built).value()).first->second;
  };

  std::array<float, max_layers> contrast{};
  std::array<float, max_layers> offset{};
  std::array<float, max_layers> saturation{};
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const float brightness = 0.25f * layers[i].lightness;
    contrast[i] = 0.40f * layers[i].lightness + 1.0f;
    offset[i] = 0.5f + brightness - 0.5f * contrast[i];
    saturation[i] = layers[i].saturation;
  }
  const auto use = [&](const gl::Program& program) {
    const GLuint p = program.id();
    glProgramUniform1fv(p, detail::uniform_location(program, "u_contrast"), max_layers, contrast.data());
    glProgramUniform1fv(p, detail::uniform_location(program, "u_offset"), max_layers, offset.data());
    glProgramUniform1fv(p, detail::uniform_location(program, "u_saturation"), max_layers, saturation.data());
    if (picks != nullptr && !picks->images.empty()) {
      glProgramUniform4fv(p, detail::uniform_location(program, "u_image_select"), max_layers, &picks->select[0].x);
      glProgramUniform1fv(p, detail::uniform_location(program, "u_image_only"), max_layers, picks->only.data());
    }
    glUseProgram(p);
  };
  const bool split = dilation != nullptr && split_tiles_;
  const bool gather = split && gather_margin_ && dilation->live_tiles(DilationMap::TileKind::margin) > 0;
  // Every variant is built before anything is drawn: a build error leaves the target untouched.
  auto main_program = program_of(mesh != nullptr ? 'M' : dilation != nullptr ? 'D' : 'S');
  if (!main_program) return main_program.error();
  const gl::Program* interior_program = nullptr;
  const gl::Program* gather_program = nullptr;
  if (split) {
    auto built = program_of('I');
    if (!built) return built.error();
    interior_program = *built;
  }
  if (gather) {
    auto built = program_of('G');
    if (!built) return built.error();
    gather_program = *built;
  }

  const bool last_slice = slice + 1 == slices;
  detail::bind_target(target);
  if ((mesh != nullptr || dilation != nullptr) && slice == 0) detail::clear_bound_target();
  glBindTextureUnit(0, source);
  for (std::size_t k = 0; k < textures.size(); ++k) glBindTextureUnit(static_cast<GLuint>(k + 2), textures[k]);
  if (dilation != nullptr) {
    glBindTextureUnit(1, dilation->texture());
  } else if (mesh == nullptr) {
    glBindTextureUnit(1, coverage);
  }
  if (mesh != nullptr) {
    use(**main_program);
    mesh->draw();
  } else if (split) {
    // Interior tiles need neither the map nor a coverage test; the others go through the map.
    const auto share = static_cast<std::size_t>(slice);
    const auto shares = static_cast<std::size_t>(slices);
    use(*interior_program);
    dilation->draw_live_tiles(DilationMap::TileKind::interior, share, shares);
    use(**main_program);
    dilation->draw_live_tiles(DilationMap::TileKind::edge, share, shares);
    if (last_slice) {
      if (gather) {
        // Margin-only tiles copy texels the draws above (and earlier slices) wrote: read back
        // after a barrier.
        glTextureBarrier();
        glBindTextureUnit(0, target.texture);
        use(*gather_program);
      }
      dilation->draw_live_tiles(DilationMap::TileKind::margin);
    }
  } else if (dilation != nullptr) {
    use(**main_program);
    dilation->draw_live_tiles();
  } else {
    use(**main_program);
    glBindVertexArray(empty_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  }
  glUseProgram(0);
  for (std::size_t k = 0; k < textures.size() + 2; ++k) glBindTextureUnit(static_cast<GLuint>(k), 0);
  return Ok{};
}

}  // namespace herd::render
