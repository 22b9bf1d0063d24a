#include "coat_memory.hpp"

#include <gtest/gtest.h>

namespace herd::scenes {
namespace {

TEST(CoatMemory, ALayerHoldsItsWholeMipChain) {
  EXPECT_EQ(mipmapped_rgba8_bytes(1), 4u);
  EXPECT_EQ(mipmapped_rgba8_bytes(4), (16u + 4u + 1u) * 4u);
  EXPECT_EQ(mipmapped_rgba8_bytes(1024), 5592404u);  // 4 bytes × (1024² + 512² + … + 1²)
}

TEST(CoatMemory, TheAutomaticSizeFollowsTheBaseCoatAndTheMemory) {
  constexpr std::uint64_t mib = 1u << 20;
  // Ten 1024² layers (56 MB) fit 512 MiB; a 256² base coat caps the size at 256.
  EXPECT_EQ(coat_texture_size(0, 1024, 10, 512 * mib).value(), 1024);
  EXPECT_EQ(coat_texture_size(0, 256, 10, 512 * mib).value(), 256);
  // 1,001 layers of 1024² do not fit 512 MiB, of 256² they do.
  EXPECT_EQ(coat_texture_size(0, 1024, 1001, 512 * mib).value(), 256);
  // Never below the floor, and then an Error if even that does not fit.
  EXPECT_EQ(coat_texture_size(0, 16, 1, 512 * mib).value(), min_auto_texture_size);
  EXPECT_FALSE(coat_texture_size(0, 1024, 100000, 64 * mib).has_value());
}

TEST(CoatMemory, ARequestedSizeIsKeptOrRefused) {
  constexpr std::uint64_t mib = 1u << 20;
  EXPECT_EQ(coat_texture_size(128, 1024, 10, 512 * mib).value(), 128);
  const Result<int> refused = coat_texture_size(1024, 1024, 1001, 512 * mib);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(
      refused.error().message,
      "texture size 1024: 1001 layers need 5339 MiB, more than the 512 MiB texture memory allowed (choose "
      "a smaller texture size)");
}

}  // namespace
}  // namespace herd::scenes
