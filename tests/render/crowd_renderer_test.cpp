#include "herd/render/crowd_renderer.hpp"
#include "herd/render/line_overlay.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "gl_test_context.hpp"
#include "herd/anim/clip.hpp"
#include "herd/anim/coat_atlas.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/levels.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/model_queries.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/anim/skinning_palette_job.hpp"
#include "herd/render/image_io.hpp"
#include "horse_psnr.hpp"

namespace herd::render {
namespace {

using herd::render::testing::GlTest;

constexpr int frame_width = 320;
constexpr int frame_height = 180;

// A small skinned stand-in for the horse: a box (0.6 × 1 × 2 m, standing 0.4 m off the ground)
// bound entirely to joint 1, textured with a solid `grey` image.
anim::Model box_model(int texture_size = 8, std::uint8_t grey = 200) {
  anim::Model model;
  model.skeleton.joints.resize(2);
  model.skeleton.joints[0].name = "root";
  model.skeleton.joints[1].name = "body";
  model.skeleton.joints[1].parent = 0;
  model.skeleton.joints[1].rest.translation = {0.0f, 0.8f, 0.0f};
  model.skeleton.joints[1].inverse_bind = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -0.8f, 0.0f));
  anim::Primitive box;
  const glm::vec3 lo(-0.3f, 0.4f, -1.0f), hi(0.3f, 1.4f, 1.0f);
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      glm::vec3 n(0.0f);
      n[axis] = side == 0 ? -1.0f : 1.0f;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(box.positions.size());
      for (int corner = 0; corner < 4; ++corner) {
        glm::vec3 p;
        p[axis] = side == 0 ? lo[axis] : hi[axis];
        p[u] = (corner == 1 || corner == 2) ? hi[u] : lo[u];
        p[v] = (corner >= 2) ? hi[v] : lo[v];
        box.positions.push_back(p);
        box.normals.push_back(n);
        box.uvs.emplace_back(0.5f, 0.5f);
        box.joints.push_back({1, 0, 0, 0});
        box.weights.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) box.indices.push_back(base + i);
    }
  }
  box.material = 0;
  model.meshes.push_back({"box", {box}});
  model.materials.push_back({"coat", glm::vec4(1.0f), 0});
  anim::Image image{"coat", texture_size, texture_size, 3, {}};
  image.pixels.assign(static_cast<std::size_t>(texture_size * texture_size * 3), grey);
  model.images.push_back(image);
  return model;
}

SideCameraConfig camera_config(int width, int height) {
  SideCameraConfig config;
  config.aspect = static_cast<float>(width) / static_cast<float>(height);
  return config;
}

// Pixel (column, row from the top) where a world point lands.
glm::ivec2 project(const Camera& camera, glm::vec3 p, int width, int height) {
  const glm::vec4 clip = camera.projection * camera.view * glm::vec4(p, 1.0f);
  const glm::vec2 ndc = glm::vec2(clip) / clip.w;
  return {static_cast<int>((ndc.x * 0.5f + 0.5f) * static_cast<float>(width)),
          static_cast<int>((0.5f - ndc.y * 0.5f) * static_cast<float>(height))};
}

glm::ivec3 pixel(const anim::Image& image, glm::ivec2 at) {
  const std::size_t i = (static_cast<std::size_t>(at.y) * static_cast<std::size_t>(image.width) +
                         static_cast<std::size_t>(at.x)) *
                        4;
  return {image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]};
}

bool differs(glm::ivec3 a, glm::ivec3 b) {
  const glm::ivec3 d = glm::abs(a - b);
  return d.x + d.y + d.z > 24;
}

struct Frame {
  std::vector<glm::mat4> palettes;
  std::vector<glm::mat4> transforms;
  std::vector<std::uint32_t> layers;
  std::vector<std::uint8_t> levels;  ///< empty: every instance draws level 0
  std::vector<std::uint8_t> arrays;  ///< empty: every instance's layer is in coat array 0
  [[nodiscard]] CrowdInstances instances() const { return {palettes, transforms, layers, levels, arrays}; }
};

// `zs.size()` boxes in bind pose on the lane (x = 0) at the given z.
Frame lane_frame(const std::vector<float>& zs, int joints = 2) {
  Frame frame;
  for (float z : zs) {
    frame.palettes.insert(frame.palettes.end(), static_cast<std::size_t>(joints), glm::mat4(1.0f));
    frame.transforms.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, z)));
    frame.layers.push_back(CrowdRenderer::base_layer);
  }
  return frame;
}

class CrowdRendererTest : public GlTest {
 protected:
  anim::Image render(CrowdRenderer& renderer, const Frame& frame, int width = frame_width,
                     int height = frame_height) {
    auto target = OffscreenTarget::create(width, height);
    EXPECT_TRUE(target.has_value());
    if (!target) return {};
    const Camera camera = side_camera(camera_config(width, height));
    const Status drawn = renderer.draw(target->frame_target(), camera, Light{}, frame.instances());
    EXPECT_TRUE(drawn.has_value()) << drawn.error().message;
    auto image = target->read();
    EXPECT_TRUE(image.has_value());
    return image ? std::move(image).value() : anim::Image{};
  }
};

TEST_F(CrowdRendererTest, ThreeInstancesShowAtTheirProjectedCentres) {
  auto renderer = CrowdRenderer::create(box_model(), log, {.texture_slots = 2});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  const std::vector<float> zs = {-4.0f, 0.0f, 4.0f};
  const anim::Image background = render(*renderer, lane_frame({}));
  const anim::Image crowd = render(*renderer, lane_frame(zs));
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  for (float z : zs) {
    const glm::ivec2 at = project(camera, {0.3f, 0.9f, z}, frame_width, frame_height);
    EXPECT_TRUE(differs(pixel(crowd, at), pixel(background, at))) << "box at z = " << z;
  }
  // Between the boxes it is still background: at z = ±2 nothing stands.
  const glm::ivec2 gap = project(camera, {0.3f, 0.9f, 2.0f}, frame_width, frame_height);
  EXPECT_EQ(pixel(crowd, gap), pixel(background, gap));
  // +Z runs right to left: the box at z = 4 is left of the one at z = -4.
  EXPECT_LT(project(camera, {0, 0, 4}, frame_width, frame_height).x,
            project(camera, {0, 0, -4}, frame_width, frame_height).x);
  EXPECT_EQ(warnings(), 0u);
}

TEST_F(CrowdRendererTest, APaletteThatTranslatesMovesThePixels) {
  auto renderer = CrowdRenderer::create(box_model(), log, {.texture_slots = 2});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  const anim::Image background = render(*renderer, lane_frame({}));
  Frame frame = lane_frame({0.0f});
  const anim::Image still = render(*renderer, frame);
  frame.palettes[1] = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 3.0f));
  const anim::Image moved = render(*renderer, frame);
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  const glm::ivec2 old_centre = project(camera, {0.3f, 0.9f, 0.0f}, frame_width, frame_height);
  const glm::ivec2 new_centre = project(camera, {0.3f, 0.9f, 3.0f}, frame_width, frame_height);
  EXPECT_TRUE(differs(pixel(still, old_centre), pixel(background, old_centre)));
  EXPECT_EQ(pixel(still, new_centre), pixel(background, new_centre));
  EXPECT_EQ(pixel(moved, old_centre), pixel(background, old_centre));
  EXPECT_TRUE(differs(pixel(moved, new_centre), pixel(background, new_centre)));
}

TEST_F(CrowdRendererTest, EachInstanceShowsItsOwnTextureLayer) {
  constexpr int size = 8;
  auto renderer = CrowdRenderer::create(box_model(size), log, {.texture_slots = 2});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  ASSERT_EQ(renderer->layer_count(), 3);
  const auto solid = [&](std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    anim::Image image{"solid", size, size, 4, {}};
    for (int i = 0; i < size * size; ++i) image.pixels.insert(image.pixels.end(), {r, g, b, 255});
    auto texture = upload_texture(image, true);
    EXPECT_TRUE(texture.has_value());
    return std::move(texture).value();
  };
  const gl::Texture red = solid(220, 30, 30);
  const gl::Texture blue = solid(30, 30, 220);
  ASSERT_TRUE(renderer->set_layer(1, red.id()).has_value());
  ASSERT_TRUE(renderer->set_layer(2, blue.id()).has_value());
  Frame frame = lane_frame({-3.0f, 0.0f, 3.0f});
  frame.layers = {1, 2, CrowdRenderer::base_layer};
  const anim::Image image = render(*renderer, frame);
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  const glm::ivec3 a = pixel(image, project(camera, {0.3f, 0.9f, -3.0f}, frame_width, frame_height));
  const glm::ivec3 b = pixel(image, project(camera, {0.3f, 0.9f, 0.0f}, frame_width, frame_height));
  const glm::ivec3 c = pixel(image, project(camera, {0.3f, 0.9f, 3.0f}, frame_width, frame_height));
  EXPECT_GT(a.r, a.b + 60) << "red layer";
  EXPECT_GT(b.b, b.r + 60) << "blue layer";
  EXPECT_LT(std::abs(c.r - c.b), 40) << "grey base layer";
  // Clearing a layer puts the base coat back.
  ASSERT_TRUE(renderer->clear_layer(1).has_value());
  const anim::Image cleared = render(*renderer, frame);
  const glm::ivec3 a2 = pixel(cleared, project(camera, {0.3f, 0.9f, -3.0f}, frame_width, frame_height));
  EXPECT_LT(std::abs(a2.r - a2.b), 40);
  EXPECT_EQ(warnings(), 0u);
}

TEST_F(CrowdRendererTest, APrimitiveWithAnotherTextureKeepsItAndAFlatCoatIsNotTintedTwice) {
  constexpr int size = 8;
  // A second box beside the first (z + 2.5) on the same skin, with a blue texture of its own.
  anim::Model model = box_model(size);
  anim::Primitive beside = model.meshes[0].primitives[0];
  for (glm::vec3& p : beside.positions) p.z += 2.5f;
  beside.material = 1;
  model.meshes.push_back({"beside", {beside}});
  model.materials.push_back({"blue", glm::vec4(1.0f), 1});
  anim::Image blue{"blue", 4, 4, 3, {}};
  for (int i = 0; i < 16; ++i) blue.pixels.insert(blue.pixels.end(), {30, 30, 220});
  model.images.push_back(blue);
  auto renderer = CrowdRenderer::create(model, log, {.texture_slots = 1});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  anim::Image red{"red", size, size, 4, {}};
  for (int i = 0; i < size * size; ++i) red.pixels.insert(red.pixels.end(), {220, 30, 30, 255});
  auto coat = upload_texture(red, true);
  ASSERT_TRUE(coat.has_value());
  ASSERT_TRUE(renderer->set_layer(1, coat->id()).has_value());
  Frame frame = lane_frame({-1.0f});
  frame.layers = {1};
  const anim::Image image = render(*renderer, frame);
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  const glm::ivec3 on_coat = pixel(image, project(camera, {0.3f, 0.9f, -1.0f}, frame_width, frame_height));
  const glm::ivec3 own = pixel(image, project(camera, {0.3f, 0.9f, 1.5f}, frame_width, frame_height));
  EXPECT_GT(on_coat.r, on_coat.b + 60) << "the coat layer";
  EXPECT_GT(own.b, own.r + 60) << "its own texture, not the coat";

  // No texture anywhere: a grey factor is painted into the flat coat and drawn once, not squared.
  anim::Model flat = box_model(size);
  flat.images.clear();
  flat.materials[0] = {"grey", glm::vec4(0.5f, 0.5f, 0.5f, 1.0f), -1};
  auto flat_renderer = CrowdRenderer::create(flat, log, {.texture_slots = 1, .texture_size = size});
  ASSERT_TRUE(flat_renderer.has_value()) << flat_renderer.error().message;
  anim::Model textured = box_model(size, 188);  // 188 is linear 0.5 in sRGB
  auto textured_renderer = CrowdRenderer::create(textured, log, {.texture_slots = 1});
  ASSERT_TRUE(textured_renderer.has_value()) << textured_renderer.error().message;
  const Frame still = lane_frame({0.0f});
  const glm::ivec2 at = project(camera, {0.3f, 0.9f, 0.0f}, frame_width, frame_height);
  const glm::ivec3 a = pixel(render(*flat_renderer, still), at);
  const glm::ivec3 b = pixel(render(*textured_renderer, still), at);
  EXPECT_LE(std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b), 6) << a.r << " vs " << b.r;
  EXPECT_EQ(warnings(), 0u);
}

// A frame drawn into a part of its target (FrameTarget's x and y) lands there, the same picture
// as drawn alone, and leaves the rest as it was; bones drawn over it by the LineOverlay too.
TEST_F(CrowdRendererTest, AFrameDrawnIntoAPartOfItsTargetLeavesTheRestAlone) {
  auto renderer = CrowdRenderer::create(box_model(), log, {.texture_slots = 2});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  const anim::Image alone = render(*renderer, lane_frame({0.0f}));
  constexpr int margin = 16;
  auto wide = OffscreenTarget::create(frame_width + margin, frame_height + margin);
  ASSERT_TRUE(wide.has_value());
  gl::clear_framebuffer(wide->frame_target().framebuffer, 1.0f, 0.0f, 1.0f);
  FrameTarget part{wide->frame_target().framebuffer, frame_width, frame_height, margin, 0};
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  ASSERT_TRUE(renderer->draw(part, camera, Light{}, lane_frame({0.0f}).instances()).has_value());
  auto image = wide->read();
  ASSERT_TRUE(image.has_value());
  // GL's y = 0 is the bottom: the part fills the bottom rows, from column `margin`.
  for (int y = 0; y < frame_height + margin; ++y) {
    for (int x = 0; x < frame_width + margin; ++x) {
      const glm::ivec3 got = pixel(*image, {x, y});
      if (x < margin || y < margin) {
        ASSERT_EQ(got, glm::ivec3(255, 0, 255)) << "outside the part at " << x << "," << y;
      } else {
        // The same picture up to a level of rounding: the pixels' window coordinates differ.
        const glm::ivec3 d = glm::abs(got - pixel(alone, {x - margin, y - margin}));
        ASSERT_LE(std::max({d.x, d.y, d.z}), 1) << "inside the part at " << x << "," << y;
      }
    }
  }

  auto overlay = LineOverlay::create();
  ASSERT_TRUE(overlay.has_value()) << overlay.error().message;
  const std::vector<glm::vec3> bone = {{0.0f, 0.2f, -1.0f}, {0.0f, 1.6f, 1.0f}};
  ASSERT_TRUE(overlay->draw(part, camera, bone, glm::vec3(1.0f, 1.0f, 0.0f)).has_value());
  auto lined = wide->read();
  ASSERT_TRUE(lined.has_value());
  int yellow = 0;
  for (int y = 0; y < frame_height + margin; ++y) {
    for (int x = 0; x < frame_width + margin; ++x) {
      const bool is_yellow = pixel(*lined, {x, y}) == glm::ivec3(255, 255, 0);
      yellow += is_yellow ? 1 : 0;
      if (is_yellow) {
        EXPECT_TRUE(x >= margin && y >= margin) << "a bone pixel outside the part";
      }
    }
  }
  EXPECT_GT(yellow, 20) << "the bone shows as a line with a dot at each end";
  const glm::ivec2 middle = project(camera, {0.0f, 0.9f, 0.0f}, frame_width, frame_height) + margin;
  bool over_the_box = false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx)
      over_the_box = over_the_box || pixel(*lined, middle + glm::ivec2(dx, dy)) == glm::ivec3(255, 255, 0);
  }
  EXPECT_TRUE(over_the_box) << "the line passes over the box, not behind it";
  EXPECT_FALSE(overlay->draw(part, camera, std::span(bone).first(1), glm::vec3(1.0f)).has_value())
      << "an odd number of points is refused";
}

// A multisampled target antialiases the box's edges: the frame is the one-sample frame except at
// the edges, where pixels take colours between the box's and the background's; copies and shows
// resolve like reads, and a copy between targets of other samples is refused.
TEST_F(CrowdRendererTest, AMultisampledTargetAntialiasesTheEdges) {
  auto renderer = CrowdRenderer::create(box_model(), log, {.texture_slots = 2});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  const Frame boxes = lane_frame({-2.0f, 2.0f});
  const auto drawn = [&](const OffscreenTarget& target, const Frame& frame) {
    EXPECT_TRUE(renderer->draw(target.frame_target(), camera, Light{}, frame.instances()).has_value());
    auto image = target.read();
    EXPECT_TRUE(image.has_value());
    return image ? std::move(image).value() : anim::Image{};
  };
  auto single = OffscreenTarget::create(frame_width, frame_height);
  auto multi = OffscreenTarget::create(frame_width, frame_height, 4);
  ASSERT_TRUE(single.has_value() && multi.has_value()) << multi.error().message;
  EXPECT_EQ(multi->samples(), 4);
  const anim::Image sharp = drawn(*single, boxes);
  const anim::Image smooth = drawn(*multi, boxes);
  const anim::Image background = drawn(*single, lane_frame({}));
  int box_pixels = 0, between = 0, far_off = 0;
  for (int y = 0; y < frame_height; ++y) {
    for (int x = 0; x < frame_width; ++x) {
      const glm::ivec3 s = pixel(sharp, {x, y});
      const glm::ivec3 m = pixel(smooth, {x, y});
      if (s != pixel(background, {x, y})) ++box_pixels;
      const glm::ivec3 d = glm::abs(s - m);
      if (std::max({d.x, d.y, d.z}) > 2) ++between;
      // A pixel away from every edge (its 3 × 3 alike in the sharp frame) keeps its colour.
      bool inside = x > 0 && y > 0 && x + 1 < frame_width && y + 1 < frame_height;
      for (int dy = -1; dy <= 1 && inside; ++dy)
        for (int dx = -1; dx <= 1 && inside; ++dx) inside = pixel(sharp, {x + dx, y + dy}) == s;
      if (inside && std::max({d.x, d.y, d.z}) > 8) ++far_off;
    }
  }
  ASSERT_GT(box_pixels, 200);
  EXPECT_GT(between, 20) << "the edges blend";
  EXPECT_LT(between, box_pixels / 2) << "only the edges";
  EXPECT_EQ(far_off, 0) << "away from the edges the frame is the one-sample frame";

  auto copy = OffscreenTarget::create(frame_width, frame_height, 4);
  ASSERT_TRUE(copy.has_value());
  ASSERT_TRUE(multi->copy_to(*copy).has_value());
  auto copied = copy->read();
  ASSERT_TRUE(copied.has_value());
  EXPECT_EQ(copied->pixels, smooth.pixels);
  ASSERT_TRUE(multi->show_in(single->frame_target()).has_value());
  auto shown = single->read();
  ASSERT_TRUE(shown.has_value());
  EXPECT_EQ(shown->pixels, smooth.pixels);
  EXPECT_FALSE(multi->copy_to(*single).has_value()) << "targets of other samples are refused";
  EXPECT_FALSE(OffscreenTarget::create(frame_width, frame_height, 0).has_value());
  EXPECT_FALSE(OffscreenTarget::create(frame_width, frame_height, 1 << 20).has_value());
}

// A stage drawn once and copied under each frame (CrowdDrawOptions::stage = false) gives the
// frame a full draw gives, and show_in puts it in a part of another target.
TEST_F(CrowdRendererTest, AFrameOverACopiedStageIsTheFrameDrawnWhole) {
  auto renderer = CrowdRenderer::create(box_model(), log, {.texture_slots = 2});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  const anim::Image whole = render(*renderer, lane_frame({-2.0f, 2.0f}));
  auto stage = OffscreenTarget::create(frame_width, frame_height);
  auto frame = OffscreenTarget::create(frame_width, frame_height);
  ASSERT_TRUE(stage.has_value() && frame.has_value());
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  ASSERT_TRUE(renderer->draw(stage->frame_target(), camera, Light{}, lane_frame({}).instances()).has_value());
  ASSERT_TRUE(stage->copy_to(*frame).has_value());
  ASSERT_TRUE(renderer->draw(frame->frame_target(), camera, Light{}, lane_frame({-2.0f, 2.0f}).instances(),
                             {.stage = false})
                  .has_value());
  auto over = frame->read();
  ASSERT_TRUE(over.has_value());
  EXPECT_EQ(over->pixels, whole.pixels);

  constexpr int margin = 8;
  auto wide = OffscreenTarget::create(frame_width + margin, frame_height);
  ASSERT_TRUE(wide.has_value());
  gl::clear_framebuffer(wide->frame_target().framebuffer, 0.0f, 0.0f, 1.0f);
  ASSERT_TRUE(frame->show_in({wide->frame_target().framebuffer, frame_width, frame_height, margin, 0}).has_value());
  auto shown = wide->read();
  ASSERT_TRUE(shown.has_value());
  for (int y = 0; y < frame_height; ++y) {
    ASSERT_EQ(pixel(*shown, {margin - 1, y}), glm::ivec3(0, 0, 255));
    ASSERT_EQ(pixel(*shown, {margin, y}), pixel(whole, {0, y}));
    ASSERT_EQ(pixel(*shown, {frame_width + margin - 1, y}), pixel(whole, {frame_width - 1, y}));
  }
  EXPECT_FALSE(frame->copy_to(*wide).has_value()) << "targets of other sizes are refused";
  EXPECT_FALSE(frame->show_in(wide->frame_target()).has_value());
}

TEST_F(CrowdRendererTest, TwoRendersAreBitIdentical) {
  auto renderer = CrowdRenderer::create(box_model(), log, {.texture_slots = 2});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  const Frame frame = lane_frame({-2.5f, 1.0f, 3.5f});
  const anim::Image first = render(*renderer, frame);
  const anim::Image second = render(*renderer, frame);
  ASSERT_FALSE(first.pixels.empty());
  EXPECT_EQ(first.pixels, second.pixels);
}

TEST_F(CrowdRendererTest, BadInputDrawsNothingAndIsLogged) {
  auto renderer = CrowdRenderer::create(box_model(), log, {.texture_slots = 2});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  auto target = OffscreenTarget::create(frame_width, frame_height);
  ASSERT_TRUE(target.has_value());
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  // A known colour in the target: a skipped frame must leave it untouched.
  const std::array<float, 4> magenta = {1.0f, 0.0f, 1.0f, 1.0f};
  glClearNamedFramebufferfv(target->frame_target().framebuffer, GL_COLOR, 0, magenta.data());

  Frame short_palettes = lane_frame({0.0f, 2.0f});
  short_palettes.palettes.pop_back();
  auto status = renderer->draw(target->frame_target(), camera, Light{}, short_palettes.instances());
  ASSERT_FALSE(status.has_value());
  EXPECT_NE(status.error().message.find("palettes"), std::string::npos) << status.error().message;

  Frame bad_layer = lane_frame({0.0f});
  bad_layer.layers[0] = 3;
  status = renderer->draw(target->frame_target(), camera, Light{}, bad_layer.instances());
  ASSERT_FALSE(status.has_value());
  EXPECT_NE(status.error().message.find("layers[0] = 3"), std::string::npos) << status.error().message;

  Frame missing_layers = lane_frame({0.0f});
  missing_layers.layers.clear();
  EXPECT_FALSE(
      renderer->draw(target->frame_target(), camera, Light{}, missing_layers.instances()).has_value());
  EXPECT_FALSE(
      renderer
          ->draw({target->frame_target().framebuffer, 0, 0}, camera, Light{}, lane_frame({0.0f}).instances())
          .has_value());
  EXPECT_FALSE(renderer->draw({987654, 16, 16}, camera, Light{}, lane_frame({0.0f}).instances()).has_value());
  EXPECT_EQ(log.count(LogLevel::warning, "frame skipped"), 5u);

  auto image = target->read();
  ASSERT_TRUE(image.has_value());
  for (std::size_t i = 0; i < image->pixels.size(); i += 4) {
    ASSERT_EQ(image->pixels[i + 0], 255);
    ASSERT_EQ(image->pixels[i + 1], 0);
  }

  // Layers: 0 is the base and can't be replaced; past the capacity there is no layer; the
  // texture must match the array's size and levels.
  anim::Image small{"small", 4, 4, 4, std::vector<std::uint8_t>(64, 100)};
  auto wrong_size = upload_texture(small, true);
  ASSERT_TRUE(wrong_size.has_value());
  anim::Image right{"right", 8, 8, 4, std::vector<std::uint8_t>(256, 100)};
  auto no_mips = upload_texture(right, false);
  ASSERT_TRUE(no_mips.has_value());
  auto good = upload_texture(right, true);
  ASSERT_TRUE(good.has_value());
  EXPECT_FALSE(renderer->set_layer(0, good->id()).has_value());
  EXPECT_FALSE(renderer->set_layer(3, good->id()).has_value());
  EXPECT_FALSE(renderer->set_layer(1, wrong_size->id()).has_value());
  EXPECT_FALSE(renderer->set_layer(1, no_mips->id()).has_value());
  EXPECT_FALSE(renderer->set_layer(1, 0).has_value());
  EXPECT_FALSE(renderer->clear_layer(7).has_value());
  EXPECT_TRUE(renderer->set_layer(2, good->id()).has_value());
}

TEST_F(CrowdRendererTest, BadModelsAreErrors) {
  anim::Model no_skeleton = box_model();
  no_skeleton.skeleton.joints.clear();
  EXPECT_FALSE(CrowdRenderer::create(no_skeleton, log).has_value());
  anim::Model bad_joint = box_model();
  bad_joint.meshes[0].primitives[0].joints[5] = {7, 0, 0, 0};
  auto result = CrowdRenderer::create(bad_joint, log);
  ASSERT_FALSE(result.has_value());
  EXPECT_NE(result.error().message.find("joints: index 7"), std::string::npos) << result.error().message;
  anim::Model short_normals = box_model();
  short_normals.meshes[0].primitives[0].normals.pop_back();
  EXPECT_FALSE(CrowdRenderer::create(short_normals, log).has_value());
  anim::Model bad_index = box_model();
  bad_index.meshes[0].primitives[0].indices[0] = 9999;
  EXPECT_FALSE(CrowdRenderer::create(bad_index, log).has_value());
  anim::Model not_square = box_model();
  not_square.images[0].width = 4;
  not_square.images[0].height = 16;
  EXPECT_FALSE(CrowdRenderer::create(not_square, log).has_value());
  anim::Model empty = box_model();
  empty.meshes.clear();
  EXPECT_FALSE(CrowdRenderer::create(empty, log).has_value());
  EXPECT_FALSE(OffscreenTarget::create(0, 10).has_value());
}

// The real horse: built once for the suite (it takes a while).
class CrowdRendererHorseTest : public CrowdRendererTest {
 protected:
  static void SetUpTestSuite() { horse = new anim::Model(anim::build_horse()); }
  static void TearDownTestSuite() {
    delete horse;
    horse = nullptr;
  }
  static anim::Model* horse;
};
anim::Model* CrowdRendererHorseTest::horse = nullptr;

// Palettes of `count` horses at walk phases i / count, spaced along the lane.
Frame walking_horses(const anim::Model& model, int count, float spacing) {
  Frame frame;
  auto skeleton = anim::build_skeleton(model.skeleton);
  EXPECT_TRUE(skeleton.has_value());
  auto clip = anim::build_clip(model.clips.at(0), *skeleton);
  EXPECT_TRUE(clip.has_value());
  const auto joints = static_cast<std::size_t>(skeleton->num_joints());
  std::vector<anim::Transform> locals(joints);
  std::vector<glm::mat4> models(joints), palette(joints);
  for (int i = 0; i < count; ++i) {
    anim::SamplingJob sampling;
    sampling.clip = &*clip;
    sampling.time = clip->duration() * static_cast<float>(i) / static_cast<float>(count);
    sampling.rest = skeleton->rest_pose();
    sampling.output = locals;
    EXPECT_TRUE(sampling.run());
    anim::LocalToModelJob to_model{skeleton->parents(), locals, glm::mat4(1.0f), models};
    EXPECT_TRUE(to_model.run());
    anim::SkinningPaletteJob skinning{models, skeleton->inverse_binds(), palette};
    EXPECT_TRUE(skinning.run());
    frame.palettes.insert(frame.palettes.end(), palette.begin(), palette.end());
    const float z = (static_cast<float>(i) - 0.5f * static_cast<float>(count - 1)) * spacing;
    frame.transforms.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, z)));
    frame.layers.push_back(CrowdRenderer::base_layer);
  }
  return frame;
}

TEST_F(CrowdRendererHorseTest, ThreeHorsesShowAtTheirProjectedCentres) {
  auto renderer = CrowdRenderer::create(*horse, log, {.texture_slots = 1});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  EXPECT_EQ(renderer->joint_count(), 48);
  const std::vector<float> zs = {-3.5f, 0.0f, 3.5f};
  const anim::Image background = render(*renderer, lane_frame({}, 48));
  const anim::Image crowd = render(*renderer, lane_frame(zs, 48));
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  for (float z : zs) {
    // The middle of the barrel, on the horse's left side (+X).
    const glm::ivec2 at = project(camera, {0.3f, 1.2f, z}, frame_width, frame_height);
    EXPECT_TRUE(differs(pixel(crowd, at), pixel(background, at))) << "horse at z = " << z;
  }
  EXPECT_EQ(warnings(), 0u);
}

TEST_F(CrowdRendererHorseTest, NineWalkingHorsesFrame) {
  constexpr int width = 1280, height = 720;
  auto renderer = CrowdRenderer::create(*horse, log, {.texture_slots = 1});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  const Frame frame = walking_horses(*horse, 9, 3.0f);
  auto target = OffscreenTarget::create(width, height);
  ASSERT_TRUE(target.has_value());
  SideCameraConfig config = camera_config(width, height);
  config.scene_width = 28.0f;
  const Camera camera = side_camera(config);
  const Status drawn = renderer->draw(target->frame_target(), camera, Light{}, frame.instances());
  ASSERT_TRUE(drawn.has_value()) << drawn.error().message;
  auto image = target->read();
  ASSERT_TRUE(image.has_value());
  // Written next to the test's working directory (the build tree) for people to look at.
  const Status written =
      write_image(*image, std::filesystem::current_path() / "crowd_renderer_nine_horses.png");
  EXPECT_TRUE(written.has_value());
  // Every horse is drawn: its barrel (the root walks up to 0.8 m ahead in the cycle, so a few
  // points along it) differs from the empty lane; the ground well in front of them does not.
  ASSERT_TRUE(renderer->draw(target->frame_target(), camera, Light{}, Frame{}.instances()).has_value());
  auto empty = target->read();
  ASSERT_TRUE(empty.has_value());
  for (int i = 0; i < 9; ++i) {
    const float z = (static_cast<float>(i) - 4.0f) * 3.0f;
    bool drawn_here = false;
    for (const float ahead : {0.0f, 0.3f, 0.6f, 0.9f}) {
      const glm::ivec2 at = project(camera, {0.3f, 1.2f, z + ahead}, width, height);
      drawn_here = drawn_here || differs(pixel(*image, at), pixel(*empty, at));
    }
    EXPECT_TRUE(drawn_here) << "horse " << i << " at z = " << z;
  }
  const glm::ivec2 ground = project(camera, {2.5f, 0.0f, 1.5f}, width, height);
  ASSERT_TRUE(ground.x >= 0 && ground.x < width && ground.y >= 0 && ground.y < height);
  EXPECT_FALSE(differs(pixel(*image, ground), pixel(*empty, ground)));
  EXPECT_EQ(warnings(), 0u);
}

}  // namespace
}  // namespace herd::render

namespace herd::render {
namespace {

using herd::testing::horse_psnr;
using herd::testing::HorsePixels;

// Compressed layers (issue 18): the base coat and a coat given to set_layer() are encoded into
// the array's blocks, a layer is 0.7 MB (BC1) or 1.4 MB (BC7) at 1024², and the horses drawn from
// them look like the RGBA8 ones; clear_layer() copies the base layer's blocks back.
TEST_F(CrowdRendererHorseTest, CompressedLayersDrawHorsesLikeTheRgba8Ones) {
  const Frame frame = walking_horses(*horse, 3, 3.5f);
  Frame on_layer_1 = frame;
  for (std::uint32_t& layer : on_layer_1.layers) layer = 1;
  // A coat for layer 1: the base coat with its colours inverted (a mipmapped RGBA8 texture).
  auto index = anim::base_coat_index(*horse);
  ASSERT_TRUE(index.has_value());
  anim::Image inverted = horse->images[*index];
  for (std::size_t i = 0; i < inverted.pixels.size(); ++i) {
    if (inverted.channels < 4 || i % 4 != 3)
      inverted.pixels[i] = static_cast<std::uint8_t>(255 - inverted.pixels[i]);
  }
  auto coat = upload_texture(inverted, true);
  ASSERT_TRUE(coat.has_value()) << coat.error().message;
  glGenerateTextureMipmap(coat->id());
  anim::Image reference[2];
  anim::Image background;
  for (CoatFormat format : {CoatFormat::rgba8, CoatFormat::bc1, CoatFormat::bc7}) {
    SCOPED_TRACE(std::string(to_string(format)));
    auto renderer = CrowdRenderer::create(*horse, log, {.texture_slots = 1, .coat_format = format});
    ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
    EXPECT_EQ(renderer->coat_format(), format);
    EXPECT_EQ(renderer->layer_bytes(), coat_bytes(renderer->texture_size(), format));
    ASSERT_TRUE(renderer->set_layer(1, coat->id()));
    const anim::Image base = render(*renderer, frame);
    const anim::Image varied = render(*renderer, on_layer_1);
    if (format != CoatFormat::rgba8) {
      // A coat already in the layers' format (a VariationJob's) goes in block for block: the
      // same frame as the RGBA8 coat encoded by set_layer(); one in the other format is refused.
      const int size = renderer->texture_size();
      auto encoder = CoatEncoder::create();
      ASSERT_TRUE(encoder.has_value()) << encoder.error().message;
      const gl::Texture blocks = gl::create_texture(GL_TEXTURE_2D);
      glTextureStorage2D(blocks.id(), mip_levels(size), gl_internal_format(format), size, size);
      ASSERT_TRUE(encoder->encode(coat->id(), size, format, blocks.id(), 0));
      ASSERT_TRUE(renderer->clear_layer(1));
      ASSERT_TRUE(renderer->set_layer(1, blocks.id()));
      EXPECT_EQ(render(*renderer, on_layer_1).pixels, varied.pixels);
      const gl::Texture other = gl::create_texture(GL_TEXTURE_2D);
      glTextureStorage2D(other.id(), mip_levels(size),
                         gl_internal_format(format == CoatFormat::bc1 ? CoatFormat::bc7 : CoatFormat::bc1),
                         size, size);
      EXPECT_FALSE(renderer->set_layer(1, other.id()));
    }
    ASSERT_TRUE(renderer->clear_layer(1));
    const anim::Image cleared = render(*renderer, on_layer_1);
    EXPECT_EQ(cleared.pixels, base.pixels) << "clear_layer() puts the base coat back";
    if (format == CoatFormat::rgba8) {
      reference[0] = base;
      reference[1] = varied;
      background = render(*renderer, lane_frame({}, 48));
      continue;
    }
    std::size_t pixels = 0;
    EXPECT_GE(horse_psnr(reference[0], base, background, HorsePixels::of_first, pixels), 30.0);
    EXPECT_GT(pixels, 2000u);
    EXPECT_GE(horse_psnr(reference[1], varied, background, HorsePixels::of_first, pixels), 30.0);
    EXPECT_LT(horse_psnr(reference[0], varied, background, HorsePixels::of_first, pixels), 20.0)
        << "layer 1 holds the coat given";
  }
  EXPECT_LT(coat_bytes(1024, CoatFormat::bc1), 750000u);
  EXPECT_EQ(warnings(), 2u) << "the two refused coats of the other format";
}

// Coat arrays by size (issue 18 §2): an instance draws its layer from the array it names; a
// smaller array's base layer is the first's base coat at its size, so a horse on it looks like one
// on the first array's; a coat goes into the array of its size only; bad arrays are refused.
TEST_F(CrowdRendererHorseTest, InstancesDrawTheirLayersFromTheArraysTheyName) {
  const int size = 1024;
  auto renderer =
      CrowdRenderer::create(*horse, log, {.texture_slots = 1, .more_coat_arrays = {{size / 4, 2}}});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  ASSERT_EQ(renderer->array_count(), 2);
  EXPECT_EQ(renderer->texture_size(1), size / 4);
  EXPECT_EQ(renderer->layer_count(1), 3);
  EXPECT_EQ(renderer->array_of_size(size / 4), 1);
  EXPECT_FALSE(renderer->array_of_size(size / 2).has_value());
  Frame frame = walking_horses(*horse, 3, 3.5f);
  const anim::Image background = render(*renderer, lane_frame({}, 48));
  const anim::Image first = render(*renderer, frame);
  frame.arrays = {1, 1, 1};
  const anim::Image small = render(*renderer, frame);
  std::size_t pixels = 0;
  EXPECT_GE(horse_psnr(first, small, background, HorsePixels::of_first, pixels), 30.0)
      << "the base coat, at a quarter of the size";
  EXPECT_GT(pixels, 2000u);
  // A quarter-size coat (the base inverted) in layer 2 of the small array: the middle horse only.
  auto index = anim::base_coat_index(*horse);
  ASSERT_TRUE(index.has_value());
  anim::Image inverted = anim::resize_image(horse->images[*index], size / 4, size / 4);
  for (std::size_t i = 0; i < inverted.pixels.size(); ++i) {
    if (inverted.channels < 4 || i % 4 != 3)
      inverted.pixels[i] = static_cast<std::uint8_t>(255 - inverted.pixels[i]);
  }
  auto coat = upload_texture(inverted, true);
  ASSERT_TRUE(coat.has_value());
  glGenerateTextureMipmap(coat->id());
  EXPECT_FALSE(renderer->set_layer(0, 1, coat->id())) << "a coat of another size than the array's";
  ASSERT_TRUE(renderer->set_layer(1, 2, coat->id()));
  frame.layers = {0, 2, 0};
  const anim::Image varied = render(*renderer, frame);
  EXPECT_LT(horse_psnr(small, varied, background, HorsePixels::of_first, pixels), 25.0);
  ASSERT_TRUE(renderer->clear_layer(1, 2));
  EXPECT_EQ(render(*renderer, frame).pixels, small.pixels);
  // Out of range: an array, a layer of the small array, a config of a size that is no halving.
  frame.arrays = {1, 2, 1};
  const Status refused =
      renderer->draw(OffscreenTarget::create(64, 36)->frame_target(), Camera{}, Light{}, frame.instances());
  EXPECT_FALSE(refused);
  frame.arrays = {1, 1, 1};
  frame.layers = {0, 3, 0};
  EXPECT_FALSE(
      renderer->draw(OffscreenTarget::create(64, 36)->frame_target(), Camera{}, Light{}, frame.instances()));
  EXPECT_FALSE(renderer->set_layer(2, 1, coat->id()));
  EXPECT_FALSE(CrowdRenderer::create(*horse, log, {.texture_slots = 1, .more_coat_arrays = {{size / 3, 2}}}));
  EXPECT_FALSE(CrowdRenderer::create(*horse, log, {.texture_slots = 1, .more_coat_arrays = {{size / 4, 0}}}));
  EXPECT_EQ(warnings(), 4u) << "each refused call warned once (create() returns its Error)";
}

// Levels of detail (issue 17): each instance draws the level it names, placed and coated as its
// own; level 0 is the frame without levels, bit for bit; a coarse level still looks like the
// horse; a level the model lacks is refused.
TEST_F(CrowdRendererHorseTest, EachInstanceDrawsTheLevelItNames) {
  anim::Model model = *horse;
  anim::build_levels(model);
  auto renderer = CrowdRenderer::create(model, log, {.texture_slots = 1});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  const int levels = renderer->level_count();
  ASSERT_EQ(levels, static_cast<int>(anim::level_errors(model).size()));
  ASSERT_GE(levels, 4);
  const auto coarsest = static_cast<std::uint8_t>(levels - 1);
  Frame frame = walking_horses(model, 3, 3.5f);
  const anim::Image background = render(*renderer, lane_frame({}, 48));
  const anim::Image full = render(*renderer, frame);
  frame.levels = {0, 0, 0};
  EXPECT_EQ(render(*renderer, frame).pixels, full.pixels) << "level 0 is the full mesh";
  std::size_t pixels = 0;
  for (std::uint8_t level = 1; level <= coarsest; ++level) {
    frame.levels.assign(3, level);
    const anim::Image coarse = render(*renderer, frame);
    EXPECT_NE(coarse.pixels, full.pixels) << "level " << int(level) << " draws other triangles";
    EXPECT_GE(horse_psnr(full, coarse, background, HorsePixels::of_first, pixels), 20.0)
        << "level " << int(level);
    EXPECT_GT(pixels, 2000u);
  }
  // Mixed in one frame: the middle horse on level 0 is pixel for pixel the full frame's middle
  // horse (so the sorted draws kept each instance's own palette and transform); the outer ones
  // on the coarsest level are not.
  frame.levels = {coarsest, 0, coarsest};
  const anim::Image mixed = render(*renderer, frame);
  const Camera camera = side_camera(camera_config(frame_width, frame_height));
  const auto region_differs = [&](float z) {
    const glm::ivec2 lo = project(camera, {0.0f, 2.2f, z + 1.3f}, frame_width, frame_height);
    const glm::ivec2 hi = project(camera, {0.0f, 0.0f, z - 1.3f}, frame_width, frame_height);
    int changed = 0;
    for (int y = std::max(0, lo.y); y < std::min(frame_height, hi.y); ++y) {
      for (int x = std::max(0, lo.x); x < std::min(frame_width, hi.x); ++x)
        changed += pixel(mixed, {x, y}) != pixel(full, {x, y}) ? 1 : 0;
    }
    return changed;
  };
  EXPECT_EQ(region_differs(0.0f), 0);
  EXPECT_GT(region_differs(-3.5f), 0);
  EXPECT_GT(region_differs(3.5f), 0);

  frame.levels = {0, static_cast<std::uint8_t>(levels), 0};
  const Status past =
      renderer->draw(OffscreenTarget::create(8, 8)->frame_target(), camera, Light{}, frame.instances());
  ASSERT_FALSE(past);
  EXPECT_NE(past.error().message.find("levels[1] = " + std::to_string(levels) + " outside 0.."),
            std::string::npos)
      << past.error().message;
  frame.levels = {0, 0};
  EXPECT_FALSE(
      renderer->draw(OffscreenTarget::create(8, 8)->frame_target(), camera, Light{}, frame.instances()));
  EXPECT_EQ(warnings(), 2u);
}

}  // namespace
}  // namespace herd::render
