#pragma once
// Shared setup of the GPU systems' tests (VariationSystem, RenderSystem, embedding): a real
// headless GL context (llvmpipe here; a missing context fails the test, it never skips it), a
// resource manager on a manual clock, a TextureVariator with the built-in horse prepared at a
// small texture size, and a Simulation of that horse with the built-in recipe.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "herd/anim/horse.hpp"
#include "herd/anim/horse_coat.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/anim/model.hpp"
#include "herd/render/clock.hpp"
#include "herd/render/context.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/log.hpp"
#include "herd/render/resource_manager.hpp"
#include "herd/render/texture_variator.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/simulation.hpp"
#include "herd/systems/variation_system.hpp"

namespace herd::systems::gpu_test {

/// Texture edge of the tests: small, so each test stays quick under the sanitizers.
inline constexpr int kTextureSize = 128;

/// The built-in horse with its coat and masks painted at `size`² (build_horse() paints 1024²),
/// built once per process.
inline const anim::Model& small_horse() {
  static const anim::Model model = anim::build_horse(kTextureSize);
  return model;
}

/// The built-in recipe's roll function.
inline RollFunction builtin_roller() { return recipe_roller(builtin_recipe().value()); }

/// A short scene, so horses recycle every few seconds.
inline SceneConfig short_scene(std::uint64_t seed) {
  SceneConfig scene;
  scene.seed = seed;
  scene.start_z = -4.0f;
  scene.end_z = 4.0f;
  scene.lanes = 3;
  scene.spacing = 2.5f;
  return scene;
}

/// A Simulation of small_horse() with the built-in recipe.
inline Simulation make_simulation(const SceneConfig& scene) {
  const anim::Model& horse = small_horse();
  return Simulation::create(horse.skeleton, horse.clips.at(0), scene, builtin_roller()).value();
}

/// FNV-1a of bytes.
inline std::uint64_t fnv(std::span<const std::uint8_t> bytes, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (std::uint8_t b : bytes) {
    h ^= b;
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// Context, resource manager (manual clock), variator and the prepared small horse.
class GpuSystemsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto context = render::create_headless_context(log);
    ASSERT_TRUE(context.has_value()) << context.error().message;
    context_ = std::move(context).value();
    resources = std::make_unique<render::ResourceManager>(clock, log);
    auto variator = render::TextureVariator::create(*resources, context_->info());
    ASSERT_TRUE(variator.has_value()) << variator.error().message;
    variator_ = std::make_unique<render::TextureVariator>(std::move(variator).value());
    auto prepared = variator_->prepare(small_horse());
    ASSERT_TRUE(prepared.has_value()) << prepared.error().message;
    prepared_ = std::make_unique<render::PreparedModel>(std::move(prepared).value());
    first_draw();
  }

  void TearDown() override {
    if (resources) {
      EXPECT_EQ(held_textures(), 0u) << "the test left textures held";
    }
    prepared_.reset();
    variator_.reset();
    resources.reset();
    context_.reset();
  }

  // llvmpipe allocates a little state at the first draw of a process that it never frees: make
  // that draw (one tiny generation) with LeakSanitizer looking away, so the leak check still
  // covers everything the systems allocate.
  void first_draw() {
#if defined(__SANITIZE_ADDRESS__)
    __lsan_disable();
#endif
    auto warm = variator_->generate(*prepared_, {}, 16, 1);
    ASSERT_TRUE(warm.has_value()) << warm.error().message;
    resources->release(*warm);
#if defined(__SANITIZE_ADDRESS__)
    __lsan_enable();
#endif
  }

  /// A VariationSystem over this fixture's variator for a run seeded `seed`.
  std::unique_ptr<VariationSystem> make_variation(std::uint64_t seed, VariationBudget budget = {},
                                                  bool enabled = true, int size = kTextureSize) {
    return std::make_unique<VariationSystem>(*variator_, *prepared_, *resources, clock, log, size,
                                             HorseRoller(builtin_roller(), seed), budget, enabled);
  }

  /// Held targets other than the prepared model's position maps: the coat textures.
  [[nodiscard]] std::size_t held_textures() const {
    std::size_t n = 0;
    for (render::TargetHandle h : resources->held()) {
      if (resources->owner(h) != render::PreparedModel::cache_owner) ++n;
    }
    return n;
  }

  /// FNV-1a of a texture's level 0 (RGBA8).
  [[nodiscard]] std::uint64_t texture_hash(std::uint32_t texture) const {
    auto image = render::read_texture(texture, 4, 0);
    EXPECT_TRUE(image.has_value()) << image.error().message;
    return image.has_value() ? fnv(image->pixels) : 0;
  }

  [[nodiscard]] const render::ContextInfo& info() const { return context_->info(); }

  render::MemoryLogger log;
  render::ManualClock clock;
  std::unique_ptr<render::Context> context_;
  std::unique_ptr<render::ResourceManager> resources;
  std::unique_ptr<render::TextureVariator> variator_;
  std::unique_ptr<render::PreparedModel> prepared_;
};

}  // namespace herd::systems::gpu_test
