#include "herd/render/crowd_renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "herd/anim/levels.hpp"
#include "herd/anim/model_queries.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/shader.hpp"

namespace herd::render {

Camera side_camera(const SideCameraConfig& config) {
  const float fov_y = glm::radians(config.fov_y_degrees);
  const float half_width_tan = config.aspect * std::tan(fov_y * 0.5f);
  const float distance = 0.5f * config.scene_width / std::max(half_width_tan, 1e-4f);
  Camera camera;
  camera.position = config.lane_centre + glm::vec3(distance, config.eye_height, 0.0f);
  const glm::vec3 target = config.lane_centre + glm::vec3(0.0f, config.look_height, 0.0f);
  camera.view = glm::lookAt(camera.position, target, glm::vec3(0.0f, 1.0f, 0.0f));
  camera.projection = glm::perspective(fov_y, config.aspect, config.near_plane, config.far_plane);
  return camera;
}

Status OffscreenTarget::copy_to(const OffscreenTarget& other) const {
  if (other.width_ != width_ || other.height_ != height_ || other.samples_ != samples_) {
    return Error{"offscreen target: copy: " + std::to_string(width_) + "x" + std::to_string(height_) + "x" +
                 std::to_string(samples_) + " into " + std::to_string(other.width_) + "x" +
                 std::to_string(other.height_) + "x" + std::to_string(other.samples_)};
  }
  glBlitNamedFramebuffer(framebuffer_.id(), other.framebuffer_.id(), 0, 0, width_, height_, 0, 0, width_, height_,
                         GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  return Ok{};
}

Status OffscreenTarget::show_in(const FrameTarget& target) const {
  if (target.width != width_ || target.height != height_) {
    return Error{"offscreen target: show: " + std::to_string(width_) + "x" + std::to_string(height_) + " into " +
                 std::to_string(target.width) + "x" + std::to_string(target.height)};
  }
  const std::uint32_t shown = resolve();
  glDisable(GL_SCISSOR_TEST);
  glBlitNamedFramebuffer(shown, target.framebuffer, 0, 0, width_, height_, target.x, target.y,
                         target.x + width_, target.y + height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  return Ok{};
}

Result<OffscreenTarget> OffscreenTarget::create(int width, int height, int samples) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width < 1 || height < 1 || width > max_size || height > max_size) {
    return Error{"offscreen target: size " + std::to_string(width) + "x" + std::to_string(height) +
                 " outside 1.." + std::to_string(max_size)};
  }
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (samples < 1 || samples > std::max(1, max_samples)) {
    return Error{"offscreen target: " + std::to_string(samples) + " samples a pixel outside 1.." +
                 std::to_string(std::max(1, max_samples))};
  }
  OffscreenTarget target;
  target.width_ = width;
  target.height_ = height;
  target.samples_ = samples;
  target.colour_ = gl::create_texture(GL_TEXTURE_2D);
  glTextureStorage2D(target.colour_.id(), 1, GL_RGBA8, width, height);
  target.depth_ = gl::create_renderbuffer();
  target.framebuffer_ = gl::create_framebuffer();
  if (samples > 1) {
    // Drawn into multisampled buffers, resolved into the colour texture's framebuffer to be read.
    target.multisampled_colour_ = gl::create_renderbuffer();
    glNamedRenderbufferStorageMultisample(target.multisampled_colour_.id(), samples, GL_RGBA8, width, height);
    glNamedRenderbufferStorageMultisample(target.depth_.id(), samples, GL_DEPTH_COMPONENT24, width, height);
    glNamedFramebufferRenderbuffer(target.framebuffer_.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                   target.multisampled_colour_.id());
    target.resolved_ = gl::create_framebuffer();
    glNamedFramebufferTexture(target.resolved_.id(), GL_COLOR_ATTACHMENT0, target.colour_.id(), 0);
    if (glCheckNamedFramebufferStatus(target.resolved_.id(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return Error{"offscreen target: framebuffer incomplete"};
  } else {
    glNamedRenderbufferStorage(target.depth_.id(), GL_DEPTH_COMPONENT24, width, height);
    glNamedFramebufferTexture(target.framebuffer_.id(), GL_COLOR_ATTACHMENT0, target.colour_.id(), 0);
  }
  glNamedFramebufferRenderbuffer(target.framebuffer_.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                 target.depth_.id());
  if (glCheckNamedFramebufferStatus(target.framebuffer_.id(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    return Error{"offscreen target: framebuffer incomplete"};
  }
  return target;
}

std::uint32_t OffscreenTarget::resolve() const {
  if (samples_ == 1) return framebuffer_.id();
  glDisable(GL_SCISSOR_TEST);
  glBlitNamedFramebuffer(framebuffer_.id(), resolved_.id(), 0, 0, width_, height_, 0, 0, width_, height_,
                         GL_COLOR_BUFFER_BIT, GL_NEAREST);
  return resolved_.id();
}

Result<anim::Image> OffscreenTarget::read() const {
  Result<anim::Image> image = read_frame(resolve(), width_, height_);
  if (!image) return Error{"offscreen target: " + image.error().message};
  return image;
}

namespace {

constexpr int default_texture_slots = 32;
constexpr int default_texture_size = 1024;
constexpr float default_ground_size = 400.0f;
constexpr float default_fade_distance = 120.0f;
constexpr float shadow_strength = 0.45f;

// How a primitive gets its colour; the values are the skin shader's `textured` uniform.
enum class Shading : int {
  factor = 0,  // its material's base colour factor
  coat = 1,    // the instance's coat layer (the coat herd varies)
  own = 2,     // a texture of its own that is not the coat, as it is
};

// A level's triangles within its primitive's element buffer.
struct IndexRange {
  GLsizei count = 0;
  std::size_t offset = 0;  // bytes
};

struct GpuPrimitive {
  gl::VertexArray vao;
  std::array<gl::Buffer, 6> buffers;  // position, normal, uv, joints, weights, indices of every level
  std::vector<IndexRange> levels;     // one per model level (anim::level_indices), finest first
  glm::vec4 base_colour{1.0f};
  Shading shading = Shading::factor;
  std::size_t own_texture = 0;  // index into State::own_textures when shading is own
};

template <class T>
gl::Buffer make_buffer(const std::vector<T>& data) {
  gl::Buffer buffer = gl::create_buffer();
  glNamedBufferStorage(buffer.id(), static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(), 0);
  return buffer;
}

int mip_count(int size) {
  int levels = 1;
  while ((size >> levels) > 0) ++levels;
  return levels;
}

// An image of 1 to 4 channels (checked by the caller) as RGBA8 texels: grey spread over RGB,
// a second channel or 255 as alpha.
std::vector<std::uint8_t> expand_to_rgba(const anim::Image& image) {
  const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  const auto c = static_cast<std::size_t>(image.channels);
  std::vector<std::uint8_t> out(count * 4);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint8_t* p = &image.pixels[i * c];
    out[i * 4 + 0] = p[0];
    out[i * 4 + 1] = c >= 3 ? p[1] : p[0];
    out[i * 4 + 2] = c >= 3 ? p[2] : p[0];
    out[i * 4 + 3] = c == 4 ? p[3] : (c == 2 ? p[1] : 255);
  }
  return out;
}

// The base colour image as square RGBA8 texels, or an Error naming what is wrong.
Result<std::vector<std::uint8_t>> rgba_texels(const anim::Image& image) {
  if (image.width <= 0 || image.width != image.height) {
    return Error{"crowd renderer: base texture '" + image.name + "': " + std::to_string(image.width) + "x" +
                 std::to_string(image.height) + " is not square"};
  }
  const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  if (image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != count * static_cast<std::size_t>(image.channels)) {
    return Error{"crowd renderer: base texture '" + image.name + "': pixels: size does not match " +
                 std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
                 std::to_string(image.channels)};
  }
  return expand_to_rgba(image);
}

void upload_storage(gl::Buffer& buffer, const void* data, std::size_t bytes) {
  // Orphan and refill: one upload per frame, no stall on the previous frame's draw.
  glNamedBufferData(buffer.id(), static_cast<GLsizeiptr>(std::max<std::size_t>(bytes, 16)), nullptr,
                    GL_STREAM_DRAW);
  if (bytes > 0) glNamedBufferSubData(buffer.id(), 0, static_cast<GLsizeiptr>(bytes), data);
}

// The instances 0..count-1 ordered by their run (level × arrays + coat array; by index within a
// run) into `order`, and where each run ends into `ends`: a counting sort, with no allocation once
// the vectors grew. No levels given: level 0; no arrays given: array 0.
void sort_into_runs(std::span<const std::uint8_t> levels, std::span<const std::uint8_t> arrays,
                    std::size_t count, int level_count, int array_count, std::vector<std::uint32_t>& order,
                    std::vector<std::uint32_t>& ends) {
  order.resize(count);
  ends.assign(static_cast<std::size_t>(level_count * array_count), static_cast<std::uint32_t>(count));
  if (levels.empty() && arrays.empty()) {
    for (std::size_t i = 0; i < count; ++i) order[i] = static_cast<std::uint32_t>(i);
    return;
  }
  const auto run_of = [&](std::size_t i) {
    return (levels.empty() ? 0u : std::size_t{levels[i]}) * static_cast<std::size_t>(array_count) +
           (arrays.empty() ? 0u : std::size_t{arrays[i]});
  };
  std::fill(ends.begin(), ends.end(), 0u);
  for (std::size_t i = 0; i < count; ++i) ++ends[run_of(i)];
  std::uint32_t start = 0;
  for (std::uint32_t& end : ends) start += std::exchange(end, start);  // each run's start
  // Placing an instance moves its run's start on; once all are placed, it is the run's end.
  for (std::size_t i = 0; i < count; ++i) order[ends[run_of(i)]++] = static_cast<std::uint32_t>(i);
}

// Every level of layer `from` of a coat array into layer `to`, texel for texel (block for block
// when compressed: whole levels, so the small levels' partial blocks copy too).
void copy_layer(GLuint coats, int levels, int size, int from, int to) {
  for (int level = 0; level < levels; ++level) {
    const int edge = std::max(1, size >> level);
    glCopyImageSubData(coats, GL_TEXTURE_2D_ARRAY, level, 0, 0, from, coats, GL_TEXTURE_2D_ARRAY, level, 0, 0,
                       to, edge, edge, 1);
  }
}

// A base-colour image (sRGB, any size) as a mipmapped GL_SRGB8_ALPHA8 texture.
Result<gl::Texture> upload_srgb(const anim::Image& image) {
  const std::size_t count = static_cast<std::size_t>(std::max(image.width, 0)) *
                            static_cast<std::size_t>(std::max(image.height, 0));
  const auto c = static_cast<std::size_t>(image.channels);
  if (count == 0 || image.channels < 1 || image.channels > 4 || image.pixels.size() != count * c) {
    return Error{"image '" + image.name + "': pixels: size does not match " + std::to_string(image.width) +
                 "x" + std::to_string(image.height) + "x" + std::to_string(image.channels)};
  }
  const std::vector<std::uint8_t> rgba = expand_to_rgba(image);
  gl::Texture texture = gl::create_texture(GL_TEXTURE_2D);
  glTextureStorage2D(texture.id(), mip_count(std::max(image.width, image.height)), GL_SRGB8_ALPHA8,
                     image.width, image.height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(texture.id(), 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                      rgba.data());
  glGenerateTextureMipmap(texture.id());
  return texture;
}

}  // namespace

// One size class of coats: a 2D array texture whose layer 0 is the base coat at its size.
struct CoatArray {
  gl::Texture coats;
  int size = 0;    // its layers' edge
  int levels = 1;  // mip levels
  int layers = 1;  // base layer included
};

struct CrowdRenderer::State {
  Logger* logger = nullptr;
  CrowdRendererConfig config;
  int joints = 0;
  std::vector<GpuPrimitive> primitives;
  std::vector<gl::Texture> own_textures;  // the images of primitives not on the coat
  glm::vec3 footprint_centre{0.0f};
  glm::vec2 shadow_radii{0.5f};
  gl::Program skin, sky, ground, shadow;
  gl::VertexArray empty_vao;
  gl::Buffer palettes, transforms, layer_ids, draw_order;
  int detail_levels = 1;                // anim::level_errors(model).size()
  std::vector<std::uint32_t> order;     // this frame's instances sorted by level and coat array
  std::vector<std::uint32_t> run_ends;  // per level × arrays + array: end of its run in `order`
  std::vector<CoatArray> arrays;        // [0] at config.texture_size, then config.more_coat_arrays
  gl::Sampler sampler;
  std::optional<CoatEncoder> encoder;  // with compressed coats

  Status fail(std::string message) const {
    logger->log(LogLevel::warning, message);
    return Error{std::move(message)};
  }
  // The array `array` names when `layer` is one of its layers a coat may go into (not the base
  // layer), or an Error naming `what` (and logged).
  Result<const CoatArray*> coat_layer(int array, std::uint32_t layer, const std::string& what) const {
    if (array < 0 || array >= static_cast<int>(arrays.size())) {
      return fail("crowd renderer: " + what + ": coat array " + std::to_string(array) + " outside 0.." +
                  std::to_string(arrays.size() - 1))
          .error();
    }
    const CoatArray& a = arrays[static_cast<std::size_t>(array)];
    if (layer == base_layer || layer >= static_cast<std::uint32_t>(a.layers)) {
      return fail("crowd renderer: " + what + ": layer " + std::to_string(layer) + " outside 1.." +
                  std::to_string(a.layers - 1))
          .error();
    }
    return &a;
  }
  // The sky and the ground over a cleared depth, into `target` (bound, its viewport set).
  void draw_stage(const FrameTarget& target, const Camera& camera, const glm::mat4& view_projection,
                  glm::vec3 light_direction, const Light& light) const {
    const CrowdRendererConfig& c = config;
    // Only the target's rectangle: the rest of a window's framebuffer stays as it was.
    glEnable(GL_SCISSOR_TEST);
    glScissor(target.x, target.y, target.width, target.height);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    // Sky: behind everything, no depth.
    glDisable(GL_DEPTH_TEST);
    glUseProgram(sky.id());
    const glm::mat4 inverse_view_projection = glm::inverse(view_projection);
    glUniformMatrix4fv(0, 1, GL_FALSE, glm::value_ptr(inverse_view_projection));
    glUniform3fv(1, 1, glm::value_ptr(camera.position));
    glUniform3fv(2, 1, glm::value_ptr(c.sky_zenith));
    glUniform3fv(3, 1, glm::value_ptr(c.sky_horizon));
    glDrawArrays(GL_TRIANGLES, 0, 3);

    // Ground, centred under the eye so it always reaches the fade distance.
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glUseProgram(ground.id());
    glUniformMatrix4fv(0, 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform2f(1, camera.position.x, camera.position.z);
    glUniform1f(2, 0.5f * c.ground_size);
    glUniform3fv(3, 1, glm::value_ptr(light_direction));
    glUniform3fv(4, 1, glm::value_ptr(light.colour));
    glUniform3fv(5, 1, glm::value_ptr(light.ambient));
    glUniform3fv(6, 1, glm::value_ptr(camera.position));
    glUniform3fv(7, 1, glm::value_ptr(c.ground_colour));
    glUniform3fv(8, 1, glm::value_ptr(c.sky_horizon));
    glUniform1f(9, c.fade_distance);
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }
};

CrowdRenderer::CrowdRenderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
CrowdRenderer::CrowdRenderer(CrowdRenderer&&) noexcept = default;
CrowdRenderer& CrowdRenderer::operator=(CrowdRenderer&&) noexcept = default;
CrowdRenderer::~CrowdRenderer() = default;

int CrowdRenderer::joint_count() const { return state_->joints; }
int CrowdRenderer::level_count() const { return state_->detail_levels; }
int CrowdRenderer::array_count() const { return static_cast<int>(state_->arrays.size()); }
int CrowdRenderer::layer_count(int array) const {
  return state_->arrays.at(static_cast<std::size_t>(array)).layers;
}
int CrowdRenderer::texture_size(int array) const {
  return state_->arrays.at(static_cast<std::size_t>(array)).size;
}
std::uint32_t CrowdRenderer::texture_array(int array) const {
  return state_->arrays.at(static_cast<std::size_t>(array)).coats.id();
}
CoatFormat CrowdRenderer::coat_format() const { return state_->config.coat_format; }
std::size_t CrowdRenderer::layer_bytes(int array) const {
  return coat_bytes(texture_size(array), state_->config.coat_format);
}
std::optional<int> CrowdRenderer::array_of_size(int size) const {
  for (std::size_t a = 0; a < state_->arrays.size(); ++a) {
    if (state_->arrays[a].size == size) return static_cast<int>(a);
  }
  return std::nullopt;
}

Result<CrowdRenderer> CrowdRenderer::create(const anim::Model& model, Logger& logger,
                                            const CrowdRendererConfig& config) {
  auto state = std::make_unique<State>();
  state->logger = &logger;
  state->config = config;
  if (state->config.ground_size <= 0.0f) state->config.ground_size = default_ground_size;
  if (state->config.fade_distance <= 0.0f) state->config.fade_distance = default_fade_distance;
  const int slots = config.texture_slots > 0 ? config.texture_slots : default_texture_slots;
  int size = 0;  // the first coat array's edge
  state->joints = static_cast<int>(model.skeleton.joints.size());
  if (state->joints == 0) return Error{"crowd renderer: model: skeleton: no joints"};

  // The base texture: the coat herd varies (anim::base_coat_image); white when there is none.
  const Result<anim::Image> base_coat =
      anim::base_coat_image(model, config.texture_size > 0 ? config.texture_size : default_texture_size);
  const anim::Image* base_image = base_coat ? &base_coat.value() : nullptr;
  std::vector<std::uint8_t> base_texels;
  if (base_image != nullptr) {
    auto texels = rgba_texels(*base_image);
    if (!texels) return texels.error();
    base_texels = std::move(texels).value();
    size = base_image->width;
  } else {
    size = config.texture_size > 0 ? config.texture_size : default_texture_size;
    base_texels.assign(static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * 4, 255);
  }
  if (config.texture_size > 0 && config.texture_size != size) {
    return Error{"crowd renderer: config: texture_size " + std::to_string(config.texture_size) +
                 " differs from the base texture's " + std::to_string(size)};
  }
  GLint max_layers = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
  if (slots + 1 > max_layers) {
    return Error{"crowd renderer: config: texture_slots " + std::to_string(slots) + " exceeds the driver's " +
                 std::to_string(max_layers - 1)};
  }
  if (config.more_coat_arrays.size() > max_coat_arrays - 1) {
    return Error{
        "crowd renderer: config: more_coat_arrays: " + std::to_string(config.more_coat_arrays.size()) +
        " arrays, at most " + std::to_string(max_coat_arrays - 1)};
  }
  for (std::size_t k = 0; k < config.more_coat_arrays.size(); ++k) {
    const CoatArrayConfig& more = config.more_coat_arrays[k];
    const bool halved = more.size >= 4 && more.size <= size && size % more.size == 0 &&
                        std::has_single_bit(static_cast<unsigned>(size / more.size));
    if (!halved || more.slots < 1 || more.slots + 1 > max_layers) {
      return Error{"crowd renderer: config: more_coat_arrays[" + std::to_string(k) +
                   "]: " + std::to_string(more.slots) + " layers of " + std::to_string(more.size) +
                   " (an array needs 1 to " + std::to_string(max_layers - 1) + " layers of " +
                   std::to_string(size) + " halved zero or more times, at least 4)"};
    }
  }

  // Primitives, each with every level of detail the model has (anim::build_levels; a model
  // without levels has one, its full mesh).
  state->detail_levels = static_cast<int>(anim::level_errors(model).size());
  const Result<std::size_t> coat_index = anim::base_coat_index(model);
  std::vector<std::size_t> own_images;  // model.images index of each of state->own_textures
  glm::vec3 lo(std::numeric_limits<float>::max());
  glm::vec3 hi(std::numeric_limits<float>::lowest());
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      const anim::Primitive& prim = model.meshes[m].primitives[p];
      const std::string where =
          "crowd renderer: mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      const std::size_t n = prim.positions.size();
      if (n == 0 || prim.indices.empty() || prim.indices.size() % 3 != 0) {
        return Error{where + ": indices: empty or not triangles"};
      }
      if (prim.normals.size() != n || prim.uvs.size() != n || prim.joints.size() != n ||
          prim.weights.size() != n) {
        return Error{where +
                     ": attributes: normals, uvs, joints and weights must have one entry per position"};
      }
      for (const auto& j : prim.joints) {
        for (std::uint16_t index : j) {
          if (index >= state->joints) {
            return Error{where + ": joints: index " + std::to_string(index) + " outside the skeleton's " +
                         std::to_string(state->joints) + " joints"};
          }
        }
      }
      for (std::size_t level = 0; level <= prim.levels.size(); ++level) {
        const std::vector<std::uint32_t>& indices = anim::level_indices(prim, level);
        if (indices.empty() || indices.size() % 3 != 0) {
          return Error{where + ": level " + std::to_string(level) + ": indices: empty or not triangles"};
        }
        for (std::uint32_t index : indices) {
          if (index >= n) {
            return Error{where + ": level " + std::to_string(level) + ": indices: " + std::to_string(index) +
                         " out of range"};
          }
        }
      }
      for (const glm::vec3& v : prim.positions) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
      }
      GpuPrimitive gpu;
      gpu.buffers[0] = make_buffer(prim.positions);
      gpu.buffers[1] = make_buffer(prim.normals);
      gpu.buffers[2] = make_buffer(prim.uvs);
      gpu.buffers[3] = make_buffer(prim.joints);
      gpu.buffers[4] = make_buffer(prim.weights);
      // Every model level's triangles, one after the other in one element buffer.
      std::vector<std::uint32_t> all_levels;
      for (int level = 0; level < state->detail_levels; ++level) {
        const std::vector<std::uint32_t>& indices =
            anim::level_indices(prim, static_cast<std::size_t>(level));
        gpu.levels.push_back(
            {static_cast<GLsizei>(indices.size()), all_levels.size() * sizeof(std::uint32_t)});
        all_levels.insert(all_levels.end(), indices.begin(), indices.end());
      }
      gpu.buffers[5] = make_buffer(all_levels);
      gpu.vao = gl::create_vertex_array();
      const GLuint vao = gpu.vao.id();
      const std::array<GLsizei, 5> strides = {sizeof(glm::vec3), sizeof(glm::vec3), sizeof(glm::vec2),
                                              sizeof(std::array<std::uint16_t, 4>), sizeof(glm::vec4)};
      for (GLuint a = 0; a < 5; ++a) {
        glVertexArrayVertexBuffer(vao, a, gpu.buffers[a].id(), 0, strides[a]);
        glVertexArrayAttribBinding(vao, a, a);
        glEnableVertexArrayAttrib(vao, a);
      }
      glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
      glVertexArrayAttribFormat(vao, 1, 3, GL_FLOAT, GL_FALSE, 0);
      glVertexArrayAttribFormat(vao, 2, 2, GL_FLOAT, GL_FALSE, 0);
      glVertexArrayAttribIFormat(vao, 3, 4, GL_UNSIGNED_SHORT, 0);
      glVertexArrayAttribFormat(vao, 4, 4, GL_FLOAT, GL_FALSE, 0);
      glVertexArrayElementBuffer(vao, gpu.buffers[5].id());
      const anim::Material* material =
          prim.material >= 0 && prim.material < static_cast<int>(model.materials.size())
              ? &model.materials[static_cast<std::size_t>(prim.material)]
              : nullptr;
      if (material != nullptr) gpu.base_colour = material->base_color;
      if (base_image != nullptr && anim::on_base_coat(model, prim)) {
        gpu.shading = Shading::coat;
        // A flat coat (no texture in the model) has each primitive's factor painted in already.
        if (!coat_index) gpu.base_colour = glm::vec4(1.0f);
      } else if (material != nullptr && material->base_color_texture >= 0 &&
                 material->base_color_texture < static_cast<int>(model.images.size())) {
        // Another texture than the coat's: drawn as it is, uploaded once however many use it.
        const auto image = static_cast<std::size_t>(material->base_color_texture);
        auto known = std::find(own_images.begin(), own_images.end(), image);
        if (known == own_images.end()) {
          auto texture = upload_srgb(model.images[image]);
          if (!texture) return Error{where + ": base colour texture: " + texture.error().message};
          state->own_textures.push_back(std::move(texture).value());
          own_images.push_back(image);
          known = own_images.end() - 1;
        }
        gpu.shading = Shading::own;
        gpu.own_texture = static_cast<std::size_t>(known - own_images.begin());
      }
      state->primitives.push_back(std::move(gpu));
    }
  }
  if (state->primitives.empty()) return Error{"crowd renderer: model: meshes: no primitives"};
  state->footprint_centre = glm::vec3(0.5f * (lo.x + hi.x), 0.0f, 0.5f * (lo.z + hi.z));
  state->shadow_radii = glm::vec2(0.5f * (hi.x - lo.x) * 1.4f, 0.5f * (hi.z - lo.z) * 0.75f);

  // Programs.
  auto skin = build_program({"crowd_skin.vert.glsl", "crowd_skin.frag.glsl"});
  if (!skin) return skin.error();
  auto sky = build_program({"crowd_sky.vert.glsl", "crowd_sky.frag.glsl"});
  if (!sky) return sky.error();
  auto ground = build_program({"crowd_ground.vert.glsl", "crowd_ground.frag.glsl"});
  if (!ground) return ground.error();
  auto shadow = build_program({"crowd_shadow.vert.glsl", "crowd_shadow.frag.glsl"});
  if (!shadow) return shadow.error();
  state->skin = std::move(skin).value();
  state->sky = std::move(sky).value();
  state->ground = std::move(ground).value();
  state->shadow = std::move(shadow).value();
  state->empty_vao = gl::create_vertex_array();
  state->palettes = gl::create_buffer();
  state->transforms = gl::create_buffer();
  state->layer_ids = gl::create_buffer();
  state->draw_order = gl::create_buffer();

  // The coat arrays: sRGB so that sampling and mip filtering happen in linear space. Every layer
  // starts as the base coat, so a slot whose variation is pending already shows a plausible horse.
  CoatArray& first = state->arrays.emplace_back();
  first.size = size;
  first.levels = mip_count(size);
  first.layers = slots + 1;
  first.coats = gl::create_texture(GL_TEXTURE_2D_ARRAY);
  const GLuint coats = first.coats.id();
  const CoatFormat format = config.coat_format;
  glTextureStorage3D(coats, first.levels, gl_srgb_internal_format(format), size, size, first.layers);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (format == CoatFormat::rgba8) {
    glTextureSubImage3D(coats, 0, 0, 0, 0, size, size, 1, GL_RGBA, GL_UNSIGNED_BYTE, base_texels.data());
    glGenerateTextureMipmap(coats);
  } else {
    // The base coat's chain made as the RGBA8 layers' is (sRGB-aware), encoded into layer 0 from
    // an RGBA8 view of it (the encoder reads the stored bytes).
    auto encoder = CoatEncoder::create();
    if (!encoder) return Error{"crowd renderer: " + encoder.error().message};
    state->encoder = std::move(encoder).value();
    gl::Texture base = gl::create_texture(GL_TEXTURE_2D);
    glTextureStorage2D(base.id(), first.levels, GL_SRGB8_ALPHA8, size, size);
    glTextureSubImage2D(base.id(), 0, 0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, base_texels.data());
    glGenerateTextureMipmap(base.id());
    GLuint bytes_view = 0;
    glGenTextures(1, &bytes_view);
    glTextureView(bytes_view, GL_TEXTURE_2D, base.id(), GL_RGBA8, 0, static_cast<GLuint>(first.levels), 0, 1);
    const Status encoded = state->encoder->encode(bytes_view, size, format, coats, 0);
    glDeleteTextures(1, &bytes_view);
    if (!encoded) return Error{"crowd renderer: " + encoded.error().message};
  }
  // The other arrays' base coat is the first's from the level of their size on (texel for texel,
  // block for block), the same coat a horse drawn that small samples from the first array.
  for (const CoatArrayConfig& more : config.more_coat_arrays) {
    CoatArray& array = state->arrays.emplace_back();
    array.size = more.size;
    array.levels = mip_count(array.size);
    array.layers = more.slots + 1;
    array.coats = gl::create_texture(GL_TEXTURE_2D_ARRAY);
    glTextureStorage3D(array.coats.id(), array.levels, gl_srgb_internal_format(format), array.size,
                       array.size, array.layers);
    const int first_level = std::countr_zero(static_cast<unsigned>(size / array.size));
    for (int level = 0; level < array.levels; ++level) {
      const int edge = std::max(1, array.size >> level);
      glCopyImageSubData(coats, GL_TEXTURE_2D_ARRAY, first_level + level, 0, 0, 0, array.coats.id(),
                         GL_TEXTURE_2D_ARRAY, level, 0, 0, 0, edge, edge, 1);
    }
  }
  for (const CoatArray& array : state->arrays) {
    for (int layer = 1; layer < array.layers; ++layer)
      copy_layer(array.coats.id(), array.levels, array.size, 0, layer);
  }
  state->sampler = gl::create_sampler();
  glSamplerParameteri(state->sampler.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glSamplerParameteri(state->sampler.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glSamplerParameteri(state->sampler.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glSamplerParameteri(state->sampler.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  if (glGetError() != GL_NO_ERROR) return Error{"crowd renderer: GL error while uploading the model"};
  return CrowdRenderer(std::move(state));
}

Status CrowdRenderer::set_layer(std::uint32_t layer, std::uint32_t texture) {
  return set_layer(0, layer, texture);
}

Status CrowdRenderer::set_layer(int array, std::uint32_t layer, std::uint32_t texture) {
  State& s = *state_;
  Result<const CoatArray*> named = s.coat_layer(array, layer, "set_layer");
  if (!named) return named.error();
  const CoatArray& a = **named;
  if (texture == 0 || glIsTexture(texture) != GL_TRUE) {
    return s.fail("crowd renderer: set_layer: " + std::to_string(texture) + " is not a texture");
  }
  GLint target = 0, width = 0, height = 0, format = 0, levels = 0;
  glGetTextureParameteriv(texture, GL_TEXTURE_TARGET, &target);
  if (target != GL_TEXTURE_2D) return s.fail("crowd renderer: set_layer: texture is not GL_TEXTURE_2D");
  glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_WIDTH, &width);
  glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_HEIGHT, &height);
  glGetTextureLevelParameteriv(texture, 0, GL_TEXTURE_INTERNAL_FORMAT, &format);
  glGetTextureParameteriv(texture, GL_TEXTURE_IMMUTABLE_LEVELS, &levels);
  if (width != a.size || height != a.size) {
    return s.fail("crowd renderer: set_layer: texture is " + std::to_string(width) + "x" +
                  std::to_string(height) + ", layers are " + std::to_string(a.size) + "x" +
                  std::to_string(a.size));
  }
  const CoatFormat layers_format = s.config.coat_format;
  const bool encoded = layers_format != CoatFormat::rgba8 &&
                       static_cast<std::uint32_t>(format) == gl_internal_format(layers_format);
  if (format != GL_RGBA8 && format != GL_SRGB8_ALPHA8 && !encoded) {
    return s.fail("crowd renderer: set_layer: texture format is neither RGBA8 nor the layers' " +
                  std::string(to_string(layers_format)));
  }
  if (levels < a.levels) {
    return s.fail("crowd renderer: set_layer: texture has " + std::to_string(levels) + " mip levels, " +
                  std::to_string(a.levels) + " needed");
  }
  if (s.encoder && !encoded) {
    if (Status status =
            s.encoder->encode(texture, a.size, layers_format, a.coats.id(), static_cast<int>(layer));
        !status) {
      return s.fail("crowd renderer: set_layer: " + status.error().message);
    }
    return Ok{};
  }
  for (int level = 0; level < a.levels; ++level) {
    const int edge = std::max(1, a.size >> level);
    glCopyImageSubData(texture, GL_TEXTURE_2D, level, 0, 0, 0, a.coats.id(), GL_TEXTURE_2D_ARRAY, level, 0, 0,
                       static_cast<GLint>(layer), edge, edge, 1);
  }
  return Ok{};
}

Status CrowdRenderer::clear_layer(std::uint32_t layer) { return clear_layer(0, layer); }

Status CrowdRenderer::clear_layer(int array, std::uint32_t layer) {
  State& s = *state_;
  Result<const CoatArray*> named = s.coat_layer(array, layer, "clear_layer");
  if (!named) return named.error();
  const CoatArray& a = **named;
  copy_layer(a.coats.id(), a.levels, a.size, 0, static_cast<int>(layer));
  return Ok{};
}

Status CrowdRenderer::draw(const FrameTarget& target, const Camera& camera, const Light& light,
                           const CrowdInstances& instances, const CrowdDrawOptions& options) {
  State& s = *state_;
  if (target.width < 1 || target.height < 1) {
    return s.fail("crowd renderer: draw: target size " + std::to_string(target.width) + "x" +
                  std::to_string(target.height) + " is empty; frame skipped");
  }
  const std::size_t count = instances.transforms.size();
  const std::size_t joints = static_cast<std::size_t>(s.joints);
  if (instances.palettes.size() != count * joints) {
    return s.fail("crowd renderer: draw: palettes: " + std::to_string(instances.palettes.size()) +
                  " matrices for " + std::to_string(count) + " instances of " + std::to_string(joints) +
                  " joints; frame skipped");
  }
  if (instances.layers.size() != count) {
    return s.fail("crowd renderer: draw: layers: " + std::to_string(instances.layers.size()) + " for " +
                  std::to_string(count) + " instances; frame skipped");
  }
  if (!instances.arrays.empty() && instances.arrays.size() != count) {
    return s.fail("crowd renderer: draw: arrays: " + std::to_string(instances.arrays.size()) + " for " +
                  std::to_string(count) + " instances; frame skipped");
  }
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t array = instances.arrays.empty() ? 0 : instances.arrays[i];
    if (array >= s.arrays.size()) {
      return s.fail("crowd renderer: draw: arrays[" + std::to_string(i) + "] = " + std::to_string(array) +
                    " outside 0.." + std::to_string(s.arrays.size() - 1) + "; frame skipped");
    }
    if (instances.layers[i] >= static_cast<std::uint32_t>(s.arrays[array].layers)) {
      return s.fail("crowd renderer: draw: layers[" + std::to_string(i) +
                    "] = " + std::to_string(instances.layers[i]) + " outside 0.." +
                    std::to_string(s.arrays[array].layers - 1) + "; frame skipped");
    }
  }
  if (!instances.levels.empty() && instances.levels.size() != count) {
    return s.fail("crowd renderer: draw: levels: " + std::to_string(instances.levels.size()) + " for " +
                  std::to_string(count) + " instances; frame skipped");
  }
  for (std::size_t i = 0; i < instances.levels.size(); ++i) {
    if (instances.levels[i] >= s.detail_levels) {
      return s.fail("crowd renderer: draw: levels[" + std::to_string(i) +
                    "] = " + std::to_string(instances.levels[i]) + " outside 0.." +
                    std::to_string(s.detail_levels - 1) + "; frame skipped");
    }
  }
  if (target.framebuffer != 0 && glIsFramebuffer(target.framebuffer) != GL_TRUE) {
    return s.fail("crowd renderer: draw: framebuffer " + std::to_string(target.framebuffer) +
                  " does not exist; frame skipped");
  }

  upload_storage(s.palettes, instances.palettes.data(), instances.palettes.size_bytes());
  upload_storage(s.transforms, instances.transforms.data(), instances.transforms.size_bytes());
  upload_storage(s.layer_ids, instances.layers.data(), instances.layers.size_bytes());
  const int array_count = static_cast<int>(s.arrays.size());
  sort_into_runs(instances.levels, instances.arrays, count, s.detail_levels, array_count, s.order,
                 s.run_ends);
  upload_storage(s.draw_order, s.order.data(), s.order.size() * sizeof(std::uint32_t));

  const glm::mat4 view_projection = camera.projection * camera.view;
  const glm::vec3 light_direction = glm::normalize(light.direction);
  const CrowdRendererConfig& c = s.config;

  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glViewport(target.x, target.y, target.width, target.height);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glBindVertexArray(s.empty_vao.id());
  if (options.stage) s.draw_stage(target, camera, view_projection, light_direction, light);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);

  if (count > 0) {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, s.palettes.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, s.transforms.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, s.layer_ids.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, s.draw_order.id());
    const auto instance_count = static_cast<GLsizei>(count);

    // Blob shadows: blended over the ground, not written to depth.
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glUseProgram(s.shadow.id());
    glUniformMatrix4fv(0, 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform1i(1, s.joints);
    glUniform3fv(2, 1, glm::value_ptr(s.footprint_centre));
    glUniform2fv(3, 1, glm::value_ptr(s.shadow_radii));
    glUniform1f(4, shadow_strength);
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, instance_count);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);

    // The crowd: one instanced draw per level, coat array and primitive, over that run of `order`.
    glUseProgram(s.skin.id());
    glUniformMatrix4fv(0, 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform1i(1, s.joints);
    glUniform3fv(2, 1, glm::value_ptr(light_direction));
    glUniform3fv(3, 1, glm::value_ptr(light.colour));
    glUniform3fv(4, 1, glm::value_ptr(light.ambient));
    glUniform3fv(5, 1, glm::value_ptr(camera.position));
    glUniform3fv(8, 1, glm::value_ptr(c.sky_horizon));
    glUniform1f(9, c.fade_distance);
    glBindSampler(0, s.sampler.id());
    glBindSampler(1, s.sampler.id());
    for (const GpuPrimitive& prim : s.primitives) {
      glUniform4fv(6, 1, glm::value_ptr(prim.base_colour));
      glUniform1i(7, static_cast<int>(prim.shading));
      if (prim.shading == Shading::own) glBindTextureUnit(1, s.own_textures[prim.own_texture].id());
      glBindVertexArray(prim.vao.id());
      std::uint32_t first = 0;
      for (std::size_t run = 0; run < s.run_ends.size(); ++run) {
        const std::uint32_t end = s.run_ends[run];
        if (end > first) {
          const IndexRange& range = prim.levels[run / static_cast<std::size_t>(array_count)];
          glBindTextureUnit(0, s.arrays[run % static_cast<std::size_t>(array_count)].coats.id());
          glUniform1ui(10, first);
          glDrawElementsInstanced(GL_TRIANGLES, range.count, GL_UNSIGNED_INT,
                                  reinterpret_cast<const void*>(range.offset),
                                  static_cast<GLsizei>(end - first));
        }
        first = end;
      }
    }
    glBindSampler(0, 0);
    glBindTextureUnit(0, 0);
    glBindSampler(1, 0);
    glBindTextureUnit(1, 0);
    for (GLuint binding = 0; binding < 4; ++binding) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, 0);
  }

  // Leave the defaults the other passes expect.
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (glGetError() != GL_NO_ERROR) return s.fail("crowd renderer: draw: GL error during the frame");
  return Ok{};
}

}  // namespace herd::render
