#include "herd/render/texture_blender.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>
#include <utility>

#include "herd/render/shader.hpp"
#include "pass_gl.hpp"

namespace herd::render {
namespace {

// Unite inputs first, each group in its given order: the running value is then the union until
// the first restrict input, and the product of that union with the restricts after.
template <class T>
std::vector<T> unite_first(std::span<const T> items, auto role_of) {
  std::vector<T> ordered(items.begin(), items.end());
  std::stable_partition(ordered.begin(), ordered.end(), [&](const T& item) { return role_of(item) == MaskRole::unite; });
  return ordered;
}

float quantise8(float v) { return std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f; }

}  // namespace

int blend_pass_count(int inputs, int units) {
  assert(units >= 2 && "blend_pass_count: needs at least 2 units");
  if (inputs <= 1) return 0;
  return (inputs - 1 + units - 2) / (units - 1);
}

float blend_reference(std::span<const float> values, std::span<const MaskRole> roles, int units) {
  assert(values.size() == roles.size() && "blend_reference: one role per value");
  assert(units >= 2 && "blend_reference: needs at least 2 units");
  struct Item {
    float value;
    MaskRole role;
  };
  std::vector<Item> items;
  for (std::size_t i = 0; i < values.size(); ++i) items.push_back({values[i], roles[i]});
  const std::vector<Item> ordered = unite_first(std::span<const Item>(items), [](const Item& i) { return i.role; });
  if (ordered.empty()) return 1.0f;
  if (ordered.size() == 1) return ordered[0].value;
  float acc = ordered[0].value;
  std::size_t next = 1;
  std::size_t per_pass = static_cast<std::size_t>(units) - 1;  // the first pass: units inputs, acc + units − 1
  while (next < ordered.size()) {
    const std::size_t end = std::min(ordered.size(), next + per_pass);
    for (; next < end; ++next) {
      const Item& item = ordered[next];
      acc = item.role == MaskRole::unite ? std::max(acc, item.value) : acc * item.value;
    }
    acc = quantise8(acc);
  }
  return acc;
}

Result<TextureBlender> TextureBlender::create(int gl_max_units, int units) {
  const int chosen = units == 0 ? gl_max_units : units;
  if (chosen < 2) return Error{"texture blender: texture units: " + std::to_string(chosen) + " (needs at least 2)"};
  if (chosen > gl_max_units) {
    return Error{"texture blender: texture units: " + std::to_string(chosen) + " requested but the GPU has " +
                 std::to_string(gl_max_units)};
  }
  TextureBlender blender;
  blender.units_ = chosen;
  auto program = build_program({"pass_quad.vert.glsl", "blend.frag.glsl"},
                               "#define HERD_BLEND_UNITS " + std::to_string(chosen) + "\n");
  if (!program) return program.error();
  blender.program_ = std::move(program).value();
  const GLuint p = blender.program_.id();
  for (int i = 0; i < chosen; ++i) {
    glProgramUniform1i(p, detail::uniform_location(blender.program_, "u_inputs[" + std::to_string(i) + "]"), i);
  }
  blender.count_ = detail::uniform_location(blender.program_, "u_count");
  blender.unite_bits_ = detail::uniform_location(blender.program_, "u_unite_bits");
  blender.inverse_size_ = detail::uniform_location(blender.program_, "u_inverse_size");
  blender.fetch_bits_ = detail::uniform_location(blender.program_, "u_fetch_bits");
  blender.empty_ = gl::create_vertex_array();
  return blender;
}

Result<BlendResult> TextureBlender::blend(ResourceManager& resources, std::span<const BlendInput> inputs, int width,
                                          int height) const {
  if (inputs.empty()) return Error{"texture blender: inputs: nothing to blend"};
  for (const BlendInput& input : inputs) {
    if (input.texture == 0) return Error{"texture blender: inputs: a mask has no texture"};
  }
  const std::vector<BlendInput> ordered = unite_first(inputs, [](const BlendInput& i) { return i.role; });
  if (ordered.size() == 1) return BlendResult{TargetHandle{}, ordered[0].texture, 0};

  const TargetKey key{width, height, TextureFormat::r8, false};
  TargetHandle targets[2];
  const GLuint p = program_.id();
  const float inverse_size[2] = {1.0f / static_cast<float>(width), 1.0f / static_cast<float>(height)};
  glProgramUniform2fv(p, inverse_size_, 1, inverse_size);
  glUseProgram(p);
  glBindVertexArray(empty_.id());

  BlendResult result;
  std::size_t next = 0;
  int current = 0;
  std::uint32_t previous = 0;
  while (next < ordered.size()) {
    if (!targets[current]) {
      auto acquired = resources.acquire(key);
      if (!acquired) {
        glBindVertexArray(0);
        glUseProgram(0);
        for (TargetHandle& t : targets) resources.release(t);
        return acquired.error();
      }
      targets[current] = *acquired;
    }
    const RenderTarget& target = *resources.get(targets[current]);
    int slot = 0;
    std::uint32_t unite_bits = 0;
    std::uint32_t fetch_bits = 0;
    if (previous != 0) {
      fetch_bits |= 1u;
      glBindTextureUnit(static_cast<GLuint>(slot++), previous);  // the running value
    }
    for (; slot < units_ && next < ordered.size(); ++slot, ++next) {
      if (ordered[next].role == MaskRole::unite) unite_bits |= 1u << slot;
      if (detail::has_size(ordered[next].texture, width, height)) fetch_bits |= 1u << slot;
      glBindTextureUnit(static_cast<GLuint>(slot), ordered[next].texture);
    }
    glProgramUniform1ui(p, fetch_bits_, fetch_bits);
    glProgramUniform1i(p, count_, slot);
    glProgramUniform1ui(p, unite_bits_, unite_bits);
    detail::bind_target(target);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    for (int s = 0; s < slot; ++s) glBindTextureUnit(static_cast<GLuint>(s), 0);
    previous = target.texture;
    ++result.passes;
    current ^= 1;
  }
  glBindVertexArray(0);
  glUseProgram(0);
  // current now names the target that was not written last.
  if (targets[current]) resources.release(targets[current]);
  result.target = targets[current ^ 1];
  result.texture = previous;
  return result;
}

Status TextureBlender::multiply_into_channels(std::span<const std::uint32_t> images,
                                              std::span<const std::uint8_t> uses, const RenderTarget& target) const {
  assert(images.size() == uses.size() && "TextureBlender::multiply_into_channels: one use per image mask");
  if (images.empty()) return Ok{};
  if (images.size() > static_cast<std::size_t>(max_products)) {
    return Error{"texture blender: image masks: " + std::to_string(images.size()) + " (at most " +
                 std::to_string(max_products) + " a pass)"};
  }
  std::uint8_t written = 0;
  bool fetch = true;
  for (std::size_t k = 0; k < images.size(); ++k) {
    if (images[k] == 0) return Error{"texture blender: image masks: a mask has no texture"};
    written |= uses[k];
    fetch = fetch && detail::same_size(images[k], target);
  }
  gl::Program& program = products_[fetch ? 1 : 0][images.size() - 1];
  if (program.id() == 0) {
    auto built = build_program({"pass_quad.vert.glsl", "image_products.frag.glsl"},
                               "#define HERD_IMAGES " + std::to_string(images.size()) + "\n" +
                                   (fetch ? "#define HERD_FETCH\n" : ""));
    if (!built) return built.error();
    program = std::move(built).value();
    for (int k = 0; k < max_products; ++k) {
      glProgramUniform1i(program.id(), detail::uniform_location(program, "u_images[" + std::to_string(k) + "]"), k);
    }
  }
  const GLuint p = program.id();
  for (std::size_t k = 0; k < images.size(); ++k) {
    const float use[4] = {(uses[k] & 1u) != 0 ? 1.0f : 0.0f, (uses[k] & 2u) != 0 ? 1.0f : 0.0f,
                          (uses[k] & 4u) != 0 ? 1.0f : 0.0f, (uses[k] & 8u) != 0 ? 1.0f : 0.0f};
    glProgramUniform4fv(p, detail::uniform_location(program, "u_use[" + std::to_string(k) + "]"), 1, use);
    glBindTextureUnit(static_cast<GLuint>(k), images[k]);
  }
  const float inverse_size[2] = {1.0f / static_cast<float>(target.key.width),
                                 1.0f / static_cast<float>(target.key.height)};
  glProgramUniform2fv(p, detail::uniform_location(program, "u_inverse_size"), 1, inverse_size);
  detail::bind_target(target);
  glColorMask((written & 1u) != 0, (written & 2u) != 0, (written & 4u) != 0, (written & 8u) != 0);
  glUseProgram(p);
  glBindVertexArray(empty_.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  for (std::size_t k = 0; k < images.size(); ++k) glBindTextureUnit(static_cast<GLuint>(k), 0);
  return Ok{};
}

}  // namespace herd::render
