#include "herd/render/resource_manager.hpp"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <vector>

#include "gl_test_context.hpp"
#include "herd/render/image_io.hpp"

namespace herd::render {
namespace {

using namespace std::chrono_literals;

class ResourceManagerTest : public testing::GlTest {
 protected:
  ManualClock clock;
  static constexpr TargetKey rgba256{256, 256, TextureFormat::rgba8, false};
  static constexpr TargetKey r8_128{128, 128, TextureFormat::r8, false};
};

TEST(TargetKey, BytesAndLevels) {
  EXPECT_EQ(mip_levels({256, 128, TextureFormat::rgba8, true}), 9);
  EXPECT_EQ(mip_levels({256, 128, TextureFormat::rgba8, false}), 1);
  EXPECT_EQ(mip_levels({1, 1, TextureFormat::r8, true}), 1);
  EXPECT_EQ(target_bytes({256, 128, TextureFormat::rgba8, false}), 256u * 128u * 4u);
  EXPECT_EQ(target_bytes({64, 64, TextureFormat::rgba16f, false}), 64u * 64u * 8u);
  // 4x2 mipmapped: 4x2 + 2x1 + 1x1 texels.
  EXPECT_EQ(target_bytes({4, 2, TextureFormat::r8, true}), 8u + 2u + 1u);
  EXPECT_EQ(target_bytes({0, 2, TextureFormat::r8, true}), 0u);
  EXPECT_EQ(channel_count(TextureFormat::rg16f), 2);
  EXPECT_EQ(bytes_per_pixel(TextureFormat::rgba32f), 16u);
  EXPECT_EQ(to_string(TextureFormat::r16f), "r16f");
  // Block-compressed coats count their 4 × 4 blocks, a level under a block taking a whole one:
  // 64², 32², 16², 8², 4² and two levels of one block.
  EXPECT_TRUE(block_compressed(TextureFormat::bc1));
  EXPECT_FALSE(block_compressed(TextureFormat::rgba8));
  EXPECT_EQ(target_bytes({64, 64, TextureFormat::bc1, true}), (256u + 64u + 16u + 4u + 1u + 1u + 1u) * 8u);
  EXPECT_EQ(target_bytes({64, 64, TextureFormat::bc7, false}), 256u * 16u);
  EXPECT_EQ(to_string(TextureFormat::bc7), "bc7");
}

// A compressed coat is a target without a framebuffer (nothing draws into it), pooled like any.
TEST_F(ResourceManagerTest, CompressedTargetsHaveNoFramebufferAndArePooled) {
  ResourceManager manager(clock, log);
  const TargetKey key{64, 64, TextureFormat::bc1, true};
  auto handle = manager.acquire(key, 7);
  ASSERT_TRUE(handle.has_value()) << handle.error().message;
  const RenderTarget* target = manager.get(*handle);
  ASSERT_NE(target, nullptr);
  EXPECT_EQ(target->framebuffer, 0u);
  GLint format = 0, levels = 0;
  glGetTextureLevelParameteriv(target->texture, 0, GL_TEXTURE_INTERNAL_FORMAT, &format);
  glGetTextureParameteriv(target->texture, GL_TEXTURE_IMMUTABLE_LEVELS, &levels);
  EXPECT_EQ(static_cast<GLenum>(format), static_cast<GLenum>(GL_COMPRESSED_RGB_S3TC_DXT1_EXT));
  EXPECT_EQ(levels, 7);
  EXPECT_EQ(manager.stats().live_textures, 1u);
  EXPECT_EQ(manager.stats().live_framebuffers, 0u);
  EXPECT_EQ(manager.stats().assigned.bytes, target_bytes(key));
  manager.release(*handle);
  auto again = manager.acquire(key);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(manager.stats().hits, 1u);
  manager.release(*again);
  EXPECT_EQ(manager.trim(), 1u);
  EXPECT_EQ(manager.stats().live_textures, 0u);
  EXPECT_EQ(manager.stats().live_framebuffers, 0u);
  EXPECT_EQ(manager.stats().live_bytes, 0u);
}

TEST_F(ResourceManagerTest, ConfigZeroMeansDefault) {
  ResourceManager manager(clock, log);
  EXPECT_EQ(manager.config().lifetime, 500ms);
  EXPECT_EQ(manager.config().free_stack_capacity, 7u);
  ResourceManager custom(clock, log, {Microseconds{100ms}, 2});
  EXPECT_EQ(custom.config().lifetime, 100ms);
  EXPECT_EQ(custom.config().free_stack_capacity, 2u);
}

TEST_F(ResourceManagerTest, AcquireGivesACompleteTargetThatRenders) {
  ResourceManager manager(clock, log);
  auto handle = manager.acquire({32, 16, TextureFormat::rgba16f, false});
  ASSERT_TRUE(handle.has_value()) << handle.error().message;
  ASSERT_TRUE(*handle);
  const RenderTarget* target = manager.get(*handle);
  ASSERT_NE(target, nullptr);
  EXPECT_TRUE(glIsTexture(target->texture));
  EXPECT_TRUE(glIsFramebuffer(target->framebuffer));
  EXPECT_EQ(glCheckNamedFramebufferStatus(target->framebuffer, GL_FRAMEBUFFER),
            static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
  EXPECT_EQ(manager.state(*handle), TargetState::intermediate);

  const float colour[4] = {0.25f, 2.0f, -1.0f, 1.0f};  // a float target keeps values outside 0..1
  glClearNamedFramebufferfv(target->framebuffer, GL_COLOR, 0, colour);
  auto pixels = read_texture_float(target->texture);
  ASSERT_TRUE(pixels.has_value()) << pixels.error().message;
  ASSERT_EQ(pixels->width, 32);
  ASSERT_EQ(pixels->height, 16);
  ASSERT_EQ(pixels->channels, 4);
  EXPECT_EQ(pixels->pixels[0], 0.25f);
  EXPECT_EQ(pixels->pixels[1], 2.0f);
  EXPECT_EQ(pixels->pixels[2], -1.0f);

  const ResourceStats& stats = manager.stats();
  EXPECT_EQ(stats.intermediate.targets, 1u);
  EXPECT_EQ(stats.intermediate.bytes, 32u * 16u * 8u);
  EXPECT_EQ(stats.live_textures, 1u);
  EXPECT_EQ(stats.live_framebuffers, 1u);
  EXPECT_EQ(stats.live_bytes, 32u * 16u * 8u);
  EXPECT_EQ(stats.misses, 1u);
  EXPECT_EQ(stats.hits, 0u);
  manager.release(*handle);
  EXPECT_EQ(warnings(), 0u);
}

TEST_F(ResourceManagerTest, StaleHandlesLookUpAsNull) {
  ResourceManager manager(clock, log);
  EXPECT_EQ(manager.get(TargetHandle{}), nullptr);
  EXPECT_EQ(manager.state(TargetHandle{}), TargetState::none);
  const TargetHandle first = manager.acquire(rgba256).value();
  const std::uint32_t texture = manager.get(first)->texture;
  EXPECT_TRUE(manager.release(first));
  EXPECT_EQ(manager.get(first), nullptr);
  EXPECT_EQ(manager.state(first), TargetState::none);

  // The same slot and GL texture come back under a new generation; the old handle stays dead.
  const TargetHandle second = manager.acquire(rgba256).value();
  EXPECT_EQ(second.index(), first.index());
  EXPECT_NE(second.generation(), first.generation());
  EXPECT_NE(second, first);
  ASSERT_NE(manager.get(second), nullptr);
  EXPECT_EQ(manager.get(second)->texture, texture);
  EXPECT_EQ(manager.get(first), nullptr);

  // A stale release is refused and logged, and harms nothing.
  EXPECT_FALSE(manager.release(first));
  EXPECT_EQ(log.count(LogLevel::warning, "is stale"), 1u);
  EXPECT_FALSE(manager.assign(first, 5));
  EXPECT_FALSE(manager.unassign(first));
  EXPECT_EQ(manager.state(second), TargetState::intermediate);
  // A handle from beyond the pool.
  EXPECT_EQ(manager.get(TargetHandle{(std::uint64_t{1} << 32) | 999}), nullptr);
  manager.release(second);
}

TEST_F(ResourceManagerTest, ReuseBeforeAllocation) {
  ResourceManager manager(clock, log);
  const TargetHandle a = manager.acquire(rgba256).value();
  const TargetHandle b = manager.acquire(rgba256).value();
  EXPECT_EQ(manager.stats().misses, 2u);
  const std::uint32_t a_texture = manager.get(a)->texture;
  manager.release(a);
  EXPECT_EQ(manager.stats().idle.targets, 1u);
  EXPECT_EQ(manager.stats().idle.bytes, target_bytes(rgba256));

  // Same key: the idle target is reused, nothing is allocated.
  const TargetHandle c = manager.acquire(rgba256).value();
  EXPECT_EQ(manager.get(c)->texture, a_texture);
  EXPECT_EQ(manager.stats().hits, 1u);
  EXPECT_EQ(manager.stats().misses, 2u);
  EXPECT_EQ(manager.stats().live_textures, 2u);

  // Another key (format or mip chain) is a miss even with an idle target around.
  manager.release(c);
  const TargetHandle d = manager.acquire(r8_128).value();
  const TargetHandle e = manager.acquire({256, 256, TextureFormat::rgba8, true}).value();
  EXPECT_EQ(manager.stats().misses, 4u);
  EXPECT_EQ(manager.stats().idle.targets, 1u);
  EXPECT_EQ(manager.stats().live_textures, 4u);
  for (TargetHandle h : {b, d, e}) manager.release(h);
}

TEST_F(ResourceManagerTest, ExpiryIsExactlyAtTheLifetime) {
  ResourceManager manager(clock, log);
  const TargetHandle handle = manager.acquire(rgba256).value();
  const std::uint32_t texture = manager.get(handle)->texture;
  clock.advance(10s);  // held targets never expire, however old
  EXPECT_EQ(manager.update(), 0u);
  EXPECT_EQ(manager.stats().intermediate.targets, 1u);

  manager.release(handle);
  clock.advance(500ms - 1us);
  EXPECT_EQ(manager.update(), 0u);
  EXPECT_EQ(manager.stats().idle.targets, 1u);
  EXPECT_EQ(manager.stats().free_stack.targets, 0u);
  clock.advance(1us);
  EXPECT_EQ(manager.update(), 1u);
  EXPECT_EQ(manager.stats().idle.targets, 0u);
  EXPECT_EQ(manager.stats().free_stack.targets, 1u);
  EXPECT_EQ(manager.stats().free_stack.bytes, target_bytes(rgba256));
  EXPECT_EQ(manager.stats().expired, 1u);
  EXPECT_TRUE(glIsTexture(texture));  // kept for reuse, not deleted

  // The free stack serves the next acquire of that key: a stack hit, no allocation.
  const TargetHandle again = manager.acquire(rgba256).value();
  EXPECT_EQ(manager.get(again)->texture, texture);
  EXPECT_EQ(manager.stats().stack_hits, 1u);
  EXPECT_EQ(manager.stats().hits, 1u);
  EXPECT_EQ(manager.stats().misses, 1u);
  EXPECT_EQ(manager.stats().free_stack.targets, 0u);
  manager.release(again);
}

TEST_F(ResourceManagerTest, AcquireExpiresOnItsOwn) {
  ResourceManager manager(clock, log, {Microseconds{100ms}, 0});
  const TargetHandle a = manager.acquire(rgba256).value();
  manager.release(a);
  clock.advance(100ms);
  // No update() call: the acquire of another key expires the idle target first.
  const TargetHandle b = manager.acquire(r8_128).value();
  EXPECT_EQ(manager.stats().free_stack.targets, 1u);
  EXPECT_EQ(manager.stats().idle.targets, 0u);
  manager.release(b);
}

TEST_F(ResourceManagerTest, TheFreeStackIsCapped) {
  ResourceManager manager(clock, log);
  std::vector<TargetHandle> handles;
  std::vector<std::uint32_t> textures;
  for (int i = 0; i < 9; ++i) {
    handles.push_back(manager.acquire({16 + i, 16, TextureFormat::rgba8, false}).value());
    textures.push_back(manager.get(handles.back())->texture);
  }
  for (TargetHandle h : handles) {
    manager.release(h);
    clock.advance(1ms);  // released in order, oldest first
  }
  clock.advance(500ms);
  EXPECT_EQ(manager.update(), 9u);
  EXPECT_EQ(manager.stats().free_stack.targets, 7u);
  EXPECT_EQ(manager.stats().deleted, 2u);
  EXPECT_EQ(manager.stats().live_textures, 7u);
  EXPECT_EQ(manager.stats().live_framebuffers, 7u);
  // The last seven to expire are kept; the two that expired first were pushed off the bottom of
  // the stack and deleted for real.
  EXPECT_FALSE(glIsTexture(textures[0]));
  EXPECT_FALSE(glIsTexture(textures[1]));
  for (int i = 2; i < 9; ++i) EXPECT_TRUE(glIsTexture(textures[std::size_t(i)])) << i;
  // A deleted key is a miss again; a kept one a hit.
  const TargetHandle miss = manager.acquire({16 + 0, 16, TextureFormat::rgba8, false}).value();
  const TargetHandle hit = manager.acquire({16 + 3, 16, TextureFormat::rgba8, false}).value();
  EXPECT_EQ(manager.get(hit)->texture, textures[3]);
  EXPECT_EQ(manager.stats().misses, 10u);
  EXPECT_EQ(manager.stats().stack_hits, 1u);
  manager.release(miss);
  manager.release(hit);
}

TEST_F(ResourceManagerTest, ConfiguredCapAndLifetime) {
  ResourceManager manager(clock, log, {Microseconds{50ms}, 2});
  std::vector<TargetHandle> handles;
  for (int i = 0; i < 4; ++i) handles.push_back(manager.acquire(r8_128).value());
  for (TargetHandle h : handles) manager.release(h);
  clock.advance(50ms - 1us);
  EXPECT_EQ(manager.update(), 0u);
  clock.advance(1us);
  EXPECT_EQ(manager.update(), 4u);
  EXPECT_EQ(manager.stats().free_stack.targets, 2u);
  EXPECT_EQ(manager.stats().live_textures, 2u);
}

TEST_F(ResourceManagerTest, AssignedTargetsBelongToTheirOwner) {
  ResourceManager manager(clock, log);
  const TargetHandle texture = manager.acquire(rgba256, 42).value();
  EXPECT_EQ(manager.state(texture), TargetState::assigned);
  EXPECT_EQ(manager.owner(texture), 42u);
  EXPECT_EQ(manager.stats().assigned.targets, 1u);
  EXPECT_EQ(manager.stats().assigned.bytes, target_bytes(rgba256));

  const TargetHandle scratch = manager.acquire(rgba256).value();
  EXPECT_EQ(manager.stats().intermediate.targets, 1u);
  EXPECT_TRUE(manager.assign(scratch, 43));  // a variation's output handed to its horse
  EXPECT_EQ(manager.stats().intermediate.targets, 0u);
  EXPECT_EQ(manager.stats().assigned.targets, 2u);
  EXPECT_TRUE(manager.unassign(scratch));
  EXPECT_EQ(manager.owner(scratch), 0u);
  EXPECT_EQ(manager.stats().intermediate.targets, 1u);
  EXPECT_TRUE(manager.assign(scratch, 42));

  clock.advance(1h);
  manager.update();
  EXPECT_EQ(manager.stats().assigned.targets, 2u);
  EXPECT_EQ(manager.release_owner(7), 0u);
  EXPECT_EQ(manager.release_owner(42), 2u);
  EXPECT_EQ(manager.get(texture), nullptr);
  EXPECT_EQ(manager.get(scratch), nullptr);
  EXPECT_EQ(manager.stats().assigned.targets, 0u);
  EXPECT_EQ(manager.stats().idle.targets, 2u);
}

TEST_F(ResourceManagerTest, CountsGoBackToZero) {
  ResourceManager manager(clock, log);
  std::vector<std::uint32_t> textures;
  std::vector<TargetHandle> handles;
  for (int round = 0; round < 3; ++round) {
    // One "variation": intermediates returned as soon as consumed, one output assigned.
    const TargetHandle a = manager.acquire(rgba256).value();
    const TargetHandle b = manager.acquire(r8_128).value();
    const TargetHandle out = manager.acquire({256, 256, TextureFormat::rgba8, true}, 100 + round).value();
    textures.push_back(manager.get(a)->texture);
    textures.push_back(manager.get(out)->texture);
    manager.release(a);
    manager.release(b);
    handles.push_back(out);
    clock.advance(200ms);
  }
  EXPECT_EQ(manager.stats().assigned.targets, 3u);
  for (TargetHandle h : handles) manager.release(h);
  clock.advance(1s);
  manager.update();
  EXPECT_EQ(manager.held().size(), 0u);
  EXPECT_EQ(manager.stats().misses, 5u);  // two intermediates reused each round, three outputs
  EXPECT_EQ(manager.stats().free_stack.targets, 5u);
  EXPECT_EQ(manager.trim(), 5u);
  const ResourceStats& stats = manager.stats();
  EXPECT_EQ(stats.live_textures, 0u);
  EXPECT_EQ(stats.live_framebuffers, 0u);
  EXPECT_EQ(stats.live_bytes, 0u);
  for (const CategoryStats* c : {&stats.assigned, &stats.intermediate, &stats.idle, &stats.free_stack}) {
    EXPECT_EQ(c->targets, 0u);
    EXPECT_EQ(c->bytes, 0u);
  }
  EXPECT_EQ(stats.hits + stats.misses, 9u);
  EXPECT_EQ(stats.deleted, stats.misses);
  for (std::uint32_t t : textures) EXPECT_FALSE(glIsTexture(t));
  EXPECT_EQ(manager.report_leaks(), 0u);
  EXPECT_EQ(warnings(), 0u);
}

TEST_F(ResourceManagerTest, LeaksAreReportedAtShutdown) {
  TargetHandle leaked;
  std::uint32_t texture = 0;
  {
    ResourceManager manager(clock, log);
    leaked = manager.acquire(rgba256, 9).value();
    const TargetHandle fine = manager.acquire(r8_128).value();
    manager.release(fine);
    texture = manager.get(leaked)->texture;
    ASSERT_EQ(manager.held().size(), 1u);
    EXPECT_EQ(manager.held()[0], leaked);
  }
  EXPECT_EQ(log.count(LogLevel::warning, "leak"), 1u);
  EXPECT_EQ(log.count(LogLevel::warning, "owner 9"), 1u);
  EXPECT_FALSE(glIsTexture(texture));  // deleted anyway: the GL side does not leak
}

TEST_F(ResourceManagerTest, BadSizesAreErrors) {
  ResourceManager manager(clock, log);
  auto zero = manager.acquire({0, 64, TextureFormat::rgba8, false});
  ASSERT_FALSE(zero.has_value());
  EXPECT_NE(zero.error().message.find("0x64 rgba8"), std::string::npos) << zero.error().message;
  EXPECT_NE(zero.error().message.find("must be positive"), std::string::npos);
  EXPECT_FALSE(manager.acquire({64, -1, TextureFormat::r8, false}).has_value());
  auto huge = manager.acquire({context->info().max_texture_size + 1, 4, TextureFormat::r8, false});
  ASSERT_FALSE(huge.has_value());
  EXPECT_NE(huge.error().message.find("GL_MAX_TEXTURE_SIZE"), std::string::npos) << huge.error().message;
  EXPECT_EQ(manager.stats().live_textures, 0u);
  EXPECT_EQ(manager.stats().misses, 0u);
}

TEST_F(ResourceManagerTest, ReusedTargetsStartWithDefaultSampling) {
  ResourceManager manager(clock, log);
  const TargetHandle a = manager.acquire(rgba256).value();
  const std::uint32_t texture = manager.get(a)->texture;
  glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_REPEAT);
  manager.release(a);
  const TargetHandle b = manager.acquire(rgba256).value();
  ASSERT_EQ(manager.get(b)->texture, texture);
  GLint filter = 0;
  GLint wrap = 0;
  glGetTextureParameteriv(texture, GL_TEXTURE_MIN_FILTER, &filter);
  glGetTextureParameteriv(texture, GL_TEXTURE_WRAP_S, &wrap);
  EXPECT_EQ(filter, GL_LINEAR);
  EXPECT_EQ(wrap, GL_CLAMP_TO_EDGE);
  manager.release(b);
}

// Releases `keys` in order, 1 ms apart, then lets them all expire onto the stack.
std::vector<std::uint32_t> stack_up(ResourceManager& manager, ManualClock& clock,
                                    const std::vector<TargetKey>& keys) {
  std::vector<TargetHandle> handles;
  std::vector<std::uint32_t> textures;
  for (const TargetKey& key : keys) {
    handles.push_back(manager.acquire(key).value());
    textures.push_back(manager.get(handles.back())->texture);
  }
  for (TargetHandle h : handles) {
    manager.release(h);
    clock.advance(1ms);
  }
  clock.advance(500ms);
  manager.update();
  return textures;
}

TEST_F(ResourceManagerTest, AFullStackGivesUpADuplicateFirst) {
  ResourceManager manager(clock, log, {Microseconds{0}, 3});
  const TargetKey a{16, 16, TextureFormat::rgba8, false};
  const TargetKey b{17, 16, TextureFormat::rgba8, false};
  const TargetKey c{18, 16, TextureFormat::rgba8, false};
  // a, b, b expire first (the stack is full), then c: the older b goes, not a at the bottom.
  const std::vector<std::uint32_t> t = stack_up(manager, clock, {a, b, b, c});
  EXPECT_EQ(manager.stats().free_stack.targets, 3u);
  EXPECT_EQ(manager.stats().evicted, 1u);
  EXPECT_EQ(manager.stats().deleted, 1u);
  EXPECT_TRUE(glIsTexture(t[0]));
  EXPECT_FALSE(glIsTexture(t[1]));
  EXPECT_TRUE(glIsTexture(t[2]));
  EXPECT_TRUE(glIsTexture(t[3]));
  // Every key on the stack still has a copy: each is a hit.
  std::vector<TargetHandle> again;
  for (const TargetKey& key : {a, b, c}) again.push_back(manager.acquire(key).value());
  EXPECT_EQ(manager.stats().stack_hits, 3u);
  EXPECT_EQ(manager.stats().misses, 4u);
  for (TargetHandle h : again) manager.release(h);
}

TEST_F(ResourceManagerTest, AFullStackGivesUpAnOlderCopyOfTheKeyComingIn) {
  ResourceManager manager(clock, log, {Microseconds{0}, 3});
  const TargetKey a{16, 16, TextureFormat::rgba8, false};
  const TargetKey b{17, 16, TextureFormat::rgba8, false};
  const TargetKey c{18, 16, TextureFormat::rgba8, false};
  // a, b, c are unique on the full stack; another b comes in: the stack's b goes, a stays.
  const std::vector<std::uint32_t> t = stack_up(manager, clock, {a, b, c, b});
  EXPECT_EQ(manager.stats().evicted, 1u);
  EXPECT_TRUE(glIsTexture(t[0]));
  EXPECT_FALSE(glIsTexture(t[1]));
  EXPECT_TRUE(glIsTexture(t[2]));
  EXPECT_TRUE(glIsTexture(t[3]));
  // With only unique keys, the bottom (the longest-waiting) goes: here a.
  const TargetKey d{19, 16, TextureFormat::rgba8, false};
  const std::vector<std::uint32_t> u = stack_up(manager, clock, {d});
  EXPECT_EQ(manager.stats().evicted, 2u);
  EXPECT_FALSE(glIsTexture(t[0]));
  EXPECT_TRUE(glIsTexture(t[2]));
  EXPECT_TRUE(glIsTexture(t[3]));
  EXPECT_TRUE(glIsTexture(u[0]));
}

TEST_F(ResourceManagerTest, KeyStatsCountEachKey) {
  ResourceManager manager(clock, log, {Microseconds{0}, 1});
  EXPECT_TRUE(manager.stats().keys.empty());
  const TargetHandle a = manager.acquire(r8_128).value();
  const TargetHandle b = manager.acquire(rgba256).value();
  const TargetHandle c = manager.acquire(rgba256).value();
  manager.release(a);
  manager.release(b);
  manager.release(c);
  const TargetHandle d = manager.acquire(rgba256).value();  // an idle hit
  manager.release(d);
  clock.advance(500ms);
  manager.update();  // three expire onto a stack of one: two are evicted
  const TargetHandle e = manager.acquire(r8_128).value();
  manager.release(e);
  EXPECT_EQ(manager.trim(), 2u);

  const std::vector<KeyStats>& keys = manager.stats().keys;
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].key, r8_128);  // in the order each key was first acquired
  EXPECT_EQ(keys[1].key, rgba256);
  std::uint64_t hits = 0;
  std::uint64_t misses = 0;
  std::uint64_t evicted = 0;
  std::uint64_t deleted = 0;
  for (const KeyStats& k : keys) {
    EXPECT_EQ(k.live, 0u);
    EXPECT_EQ(k.deleted, k.misses);  // everything made was deleted in the end
    hits += k.hits;
    misses += k.misses;
    evicted += k.evicted;
    deleted += k.deleted;
  }
  EXPECT_EQ(keys[1].hits, 1u);
  EXPECT_EQ(keys[1].misses, 2u);
  EXPECT_EQ(keys[0].expired + keys[1].expired, 3u);
  EXPECT_EQ(hits, manager.stats().hits);
  EXPECT_EQ(misses, manager.stats().misses);
  EXPECT_EQ(evicted, manager.stats().evicted);
  EXPECT_EQ(evicted, 2u);
  EXPECT_EQ(deleted, manager.stats().deleted);
}

}  // namespace
}  // namespace herd::render
