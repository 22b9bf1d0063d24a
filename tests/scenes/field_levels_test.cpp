// Levels of detail in the field view (issue 17 §4): a frame of the field's herd drawn at the
// levels a 1-pixel error allows against the same frame drawn whole, compared over the horses'
// pixels. Built from the parade's parts (stage, simulation, renderer, RenderSystem) rather than
// through a Parade, so the empty stage can be drawn to tell the horses' pixels apart.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "../../scenes/parade/parade_model.hpp"
#include "../../scenes/parade/stage.hpp"
#include "../render/horse_psnr.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/levels.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/context.hpp"
#include "herd/render/crowd_renderer.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/systems/render_system.hpp"
#include "herd/systems/simulation.hpp"

namespace herd::scenes {
namespace {

// The default field view (1,000 horses' plain and camera, 1280×720), 300 of its horses posed, on
// the base coat. Without antialiasing, a level's silhouette a fraction of a pixel off flips whole
// edge pixels between horse and grass, and most of the difference is there; with 4 samples a
// pixel the edges blend and the frame meets the 30 dB. A hole, a horse on another's
// palette or a level that pops falls far below both.
TEST(FieldLevels, LevelsAtOnePixelLookLikeTheFullMeshOverTheHorses) {
  render::StderrLogger log(render::LogLevel::warning);
  auto context = render::create_headless_context(log);
  ASSERT_TRUE(context.has_value()) << context.error().message;
  constexpr int width = 1280, height = 720, horses = 300;
  anim::Model model = anim::build_horse(128);  // the coat's size does not change the geometry
  anim::build_levels(model);
  const systems::SceneConfig scene = field_scene_for(1000, 7);
  auto simulation = systems::Simulation::create_builtin(scene);
  ASSERT_TRUE(simulation.has_value()) << simulation.error().message;
  ecs::Registry registry;
  simulation->spawn(registry, horses);
  ASSERT_TRUE(simulation->step(registry, 0.4f).has_value());
  const render::Camera camera = field_camera_for(scene, width, height);
  const StageReach reach = stage_reach(scene, true);
  auto renderer = render::CrowdRenderer::create(
      model, log,
      {.texture_slots = 2, .texture_size = 128, .ground_size = reach.ground_size, .fade_distance = reach.fade_distance});
  ASSERT_TRUE(renderer.has_value()) << renderer.error().message;
  render::ManualClock clock;
  render::ResourceManager resources(clock, log);
  const systems::LevelOfDetail detail =
      parade_level_of_detail(model, simulation->assets().skeleton, simulation->assets().clip, 1.0f);

  std::vector<systems::VariationComponent> coats(horses);
  std::vector<systems::RenderInstance> instances;
  for (std::size_t i = 0; i < coats.size(); ++i) instances.push_back({static_cast<std::uint32_t>(i), &coats[i]});
  for (const int samples : {1, 4}) {
    SCOPED_TRACE(std::to_string(samples) + " samples a pixel");
    auto target = render::OffscreenTarget::create(width, height, samples);
    ASSERT_TRUE(target.has_value()) << target.error().message;
    const auto frame = [&](bool levels, std::size_t count, std::vector<std::size_t>* drawn_per_level = nullptr) {
      systems::RenderSystem render(*renderer, resources);
      systems::LevelOfDetail chosen = detail;
      chosen.select = levels;
      EXPECT_TRUE(render.set_level_of_detail(std::move(chosen)));
      EXPECT_TRUE(render.draw_instances(std::span(instances).first(count), simulation->palettes(),
                                        target->frame_target(), camera, render::Light{}));
      if (drawn_per_level != nullptr) *drawn_per_level = render.stats().drawn_per_level;
      auto image = target->read();
      EXPECT_TRUE(image.has_value());
      return image ? std::move(image).value() : anim::Image{};
    };
    const anim::Image stage = frame(false, 0);
    const anim::Image full = frame(false, instances.size());
    std::vector<std::size_t> drawn;
    const anim::Image levels = frame(true, instances.size(), &drawn);
    ASSERT_FALSE(drawn.empty());
    std::size_t coarser = 0;
    for (std::size_t level = 1; level < drawn.size(); ++level) coarser += drawn[level];
    EXPECT_EQ(drawn[0], 0u) << "no horse of the field needs the full mesh at 1 pixel";
    EXPECT_GT(coarser, std::size_t(horses) / 2);
    std::size_t pixels = 0;
    const double psnr =
        herd::testing::horse_psnr(full, levels, stage, herd::testing::HorsePixels::of_either, pixels);
    EXPECT_GT(pixels, 50'000u);
    // Measured 26.9 dB at 1 sample and 32.5 dB at 4.
    EXPECT_GE(psnr, samples == 1 ? 24.0 : 30.0) << "over " << pixels << " pixels";
    std::printf("field view, %d sample(s) a pixel: levels at 1 px against the full mesh, %.2f dB over %zu horse pixels\n",
                samples, psnr, pixels);
  }
}

}  // namespace
}  // namespace herd::scenes
