#pragma once
// The crowd renderer: every instance of one skinned model drawn with one instanced draw per
// level of detail and primitive (the levels anim::build_levels gave the model: each instance
// names its level, the renderer sorts the frame's instances by level). Per-instance joint palettes and world
// transforms go to shader storage buffers (std430, uploaded once per frame); per-instance coats come from a
// 2D texture array with one layer per texture slot. Layer 0 always holds the model's own base texture: the
// fallback for instances whose variation is still pending. A frame is sky (gradient) + ground plane + blob
// shadows + the crowd, lit by one directional light (Lambert + ambient), written to an 8-bit target with sRGB
// encoding done in the shaders (so a window's default framebuffer and an offscreen target show the same
// colours). Needs a current GL 4.5 context for its whole life.
//
// Texture capacity: `texture_slots` layers besides layer 0 (default 32; at 1024² with mips a layer
// is about 5.6 MB in RGBA8), and as many more coat arrays as the config names, each of its own
// size and layers (size classes; each has its own base layer 0). Past an array's layers there is
// no layer to copy into: set_layer() refuses an index out of range, and the caller gives the
// extra instances layer 0 (the base coat) or shares slots.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/render/coat_encoder.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/log.hpp"

namespace herd::render {

/// A view and projection (right-handed, GL clip space) and where the eye is.
struct Camera {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::vec3 position{0.0f};
};

/// The parade's side view: the eye on +X looking along −X at a lane of horses walking toward +Z
/// (which runs right to left on screen), seeing their left side.
struct SideCameraConfig {
  float scene_width = 12.0f;                ///< metres of the lane visible across the screen at the lane
  glm::vec3 lane_centre{0.0f, 0.0f, 0.0f};  ///< a point on the lane's centre line, on the ground
  float look_height = 0.9f;                 ///< height of the point the camera looks at (above lane_centre)
  float eye_height = 1.4f;                  ///< height of the eye above the ground
  float fov_y_degrees = 30.0f;              ///< vertical field of view
  float aspect = 16.0f / 9.0f;              ///< width / height of the target
  float near_plane = 0.1f;
  float far_plane = 400.0f;
};

/// A perspective camera framing `config.scene_width` metres of the lane across the screen.
[[nodiscard]] Camera side_camera(const SideCameraConfig& config);

/// One directional light and an ambient term, linear RGB.
struct Light {
  glm::vec3 direction{0.45f, 0.8f, 0.35f};  ///< toward the light (normalised by the renderer)
  glm::vec3 colour{1.0f, 0.96f, 0.9f};
  glm::vec3 ambient{0.32f, 0.36f, 0.42f};
};

/// Where a frame goes: a framebuffer (0 = the window's default framebuffer) and the size of the
/// frame, drawn with its bottom-left corner at (x, y) of the framebuffer (GL's window
/// coordinates: a part of a window, the rest left as it was).
struct FrameTarget {
  std::uint32_t framebuffer = 0;
  int width = 0;
  int height = 0;
  int x = 0;
  int y = 0;
};

/// An RGBA8 colour + 24-bit depth framebuffer of a fixed size, with readback; multisampled when
/// asked (the frame is resolved to one colour a pixel as it is read, shown or its texture used).
class OffscreenTarget {
 public:
  /// An Error for a size outside 1..GL_MAX_RENDERBUFFER_SIZE or samples outside 1..GL_MAX_SAMPLES.
  [[nodiscard]] static Result<OffscreenTarget> create(int width, int height, int samples = 1);
  /// This target as a FrameTarget for CrowdRenderer::draw.
  [[nodiscard]] FrameTarget frame_target() const { return {framebuffer_.id(), width_, height_}; }
  /// Copies this target's colour and depth into `other`, of the same size and samples (a cached
  /// background put under a frame). An Error otherwise.
  Status copy_to(const OffscreenTarget& other) const;
  /// Copies the colour into `target`'s rectangle (its size must be this target's): a frame drawn
  /// offscreen shown in a part of a window.
  Status show_in(const FrameTarget& target) const;
  /// The colour texture (GL_TEXTURE_2D, RGBA8; GL's row 0 is the bottom of the frame), resolved
  /// from the samples drawn so far.
  [[nodiscard]] std::uint32_t colour_texture() const {
    resolve();
    return colour_.id();
  }
  /// The frame as RGBA8, rows top to bottom as seen on screen.
  [[nodiscard]] Result<anim::Image> read() const;
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  /// Samples a pixel (1: not multisampled).
  [[nodiscard]] int samples() const { return samples_; }

 private:
  OffscreenTarget() = default;
  // Multisampled: blits the samples into the colour texture; the framebuffer that holds the
  // frame at one colour a pixel, either way.
  std::uint32_t resolve() const;
  gl::Texture colour_;
  gl::Renderbuffer multisampled_colour_;  // samples > 1 only
  gl::Renderbuffer depth_;
  gl::Framebuffer framebuffer_;  // what draws render into
  gl::Framebuffer resolved_;     // samples > 1: the colour texture's
  int width_ = 0;
  int height_ = 0;
  int samples_ = 1;
};

/// What a draw puts in the frame besides the instances.
struct CrowdDrawOptions {
  /// The sky and the ground, over a cleared depth. Without them the draw keeps the target's colour
  /// and depth: a stage this renderer drew before with the same camera (a cached background that
  /// a still camera need not draw again every frame).
  bool stage = true;
};

/// A coat array besides the first: `slots` layers besides its own base layer 0, of `size`².
struct CoatArrayConfig {
  int size = 0;
  int slots = 0;
};

/// Settings; zero means the default.
struct CrowdRendererConfig {
  int texture_slots = 0;  ///< texture layers besides the base layer 0; 0 → 32
  int texture_size = 0;   ///< layer width = height; 0 → the model's base texture size (1024 if none)
  float ground_size = 0;  ///< edge of the square ground plane in metres; 0 → 400
  glm::vec3 sky_zenith{0.18f, 0.34f, 0.62f};     ///< linear RGB at the top of the sky
  glm::vec3 sky_horizon{0.62f, 0.72f, 0.82f};    ///< linear RGB at the horizon (also the ground's fade)
  glm::vec3 ground_colour{0.16f, 0.26f, 0.07f};  ///< linear RGB of the grass
  float fade_distance = 0;  ///< distance at which the ground has faded into the horizon; 0 → 120
  /// How each layer keeps its coat: RGBA8, or block-compressed by the GPU as set_layer() takes
  /// it (BC1: 0.7 MB a 1024² coat with mips, BC7: 1.4 MB, against 5.6 MB).
  CoatFormat coat_format = CoatFormat::rgba8;
  /// Coat arrays after the first (size classes, issue 18 §2), each of a size that is the first's
  /// halved zero or more times (at least 4): several may share a size, as one array holds at most
  /// GL_MAX_ARRAY_TEXTURE_LAYERS layers. Empty: the one array. At most max_coat_arrays in all.
  std::vector<CoatArrayConfig> more_coat_arrays{};
};

/// Coat arrays a crowd renderer keeps at most.
inline constexpr std::size_t max_coat_arrays = 24;

/// What one frame draws: instance i uses palettes[i·J .. i·J+J) (J = joint count), transforms[i]
/// (model → world, applied after skinning), texture layer layers[i] (0 = base texture) of coat
/// array arrays[i] (empty: array 0 for every instance) and level of detail levels[i] (0 = the
/// full mesh; empty: level 0 for every instance).
struct CrowdInstances {
  std::span<const glm::mat4> palettes;
  std::span<const glm::mat4> transforms;
  std::span<const std::uint32_t> layers;
  std::span<const std::uint8_t> levels;
  std::span<const std::uint8_t> arrays{};
};

/// Draws a crowd of one model. Not copyable; movable.
class CrowdRenderer {
 public:
  /// The texture layer every instance can use: the model's base colour texture.
  static constexpr std::uint32_t base_layer = 0;

  /// Uploads `model` (every primitive of every mesh) and builds the programs. Errors for a
  /// model without skeleton or primitives, a primitive with inconsistent attributes or a joint
  /// index outside the skeleton, or a base texture that is not square. `logger` must outlive it.
  [[nodiscard]] static Result<CrowdRenderer> create(const anim::Model& model, Logger& logger,
                                                    const CrowdRendererConfig& config = {});
  CrowdRenderer(CrowdRenderer&&) noexcept;
  CrowdRenderer& operator=(CrowdRenderer&&) noexcept;
  ~CrowdRenderer();

  /// Joints per palette (the model's skeleton).
  [[nodiscard]] int joint_count() const;
  /// Levels of detail an instance may draw (anim::level_errors(model).size(); 1 without levels).
  [[nodiscard]] int level_count() const;
  /// Coat arrays: 1 + config.more_coat_arrays.size().
  [[nodiscard]] int array_count() const;
  /// Layers in coat array `array`, base layer included (texture_slots + 1 for array 0).
  [[nodiscard]] int layer_count(int array = 0) const;
  /// Edge of coat array `array`'s layers in texels.
  [[nodiscard]] int texture_size(int array = 0) const;
  /// The first coat array of layers `size`², if there is one.
  [[nodiscard]] std::optional<int> array_of_size(int size) const;

  /// Copies a GL_TEXTURE_2D (texture_size², at least as many mip levels as the array) into
  /// `layer` (1 .. layer_count()-1) with glCopyImageSubData, every level: an RGBA8 texture as it
  /// is, or encoded into the layer's blocks when the coats are compressed; a texture already in
  /// the layers' compressed format (a VariationJob's of that coat format) block for block. An
  /// Error (and nothing copied) for layer 0 or out of range, or a texture of another size,
  /// format or fewer levels.
  Status set_layer(std::uint32_t layer, std::uint32_t texture);
  /// The same into `layer` of coat array `array` (a texture of that array's size).
  Status set_layer(int array, std::uint32_t layer, std::uint32_t texture);
  /// Puts the base texture back into `layer` (e.g. when its horse is recycled).
  Status clear_layer(std::uint32_t layer);
  /// The same in coat array `array`.
  Status clear_layer(int array, std::uint32_t layer);

  /// Draws sky, ground, shadows and the instances into `target`. With zero instances it draws
  /// the background only. Invalid input (spans of the wrong length, a layer or level out of
  /// range, an empty target) draws nothing, is logged as a warning and comes back as an Error.
  Status draw(const FrameTarget& target, const Camera& camera, const Light& light,
              const CrowdInstances& instances, const CrowdDrawOptions& options = {});

  /// Coat array `array`'s GL texture (GL_TEXTURE_2D_ARRAY, SRGB8_ALPHA8 or the compressed
  /// format's sRGB twin), for inspection.
  [[nodiscard]] std::uint32_t texture_array(int array = 0) const;
  /// How the layers keep their coats, and the bytes of one layer of `array` with its mips.
  [[nodiscard]] CoatFormat coat_format() const;
  [[nodiscard]] std::size_t layer_bytes(int array = 0) const;

 private:
  struct State;
  explicit CrowdRenderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace herd::render
