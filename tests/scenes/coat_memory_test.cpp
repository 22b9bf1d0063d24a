#include "coat_memory.hpp"

#include <gtest/gtest.h>

namespace herd::scenes {
namespace {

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

TEST(CoatMemory, CompressedCoatsKeepLargerSizesForTheSameMemory) {
  constexpr std::uint64_t mib = 1u << 20;
  // 1,001 layers within 512 MiB: 256² in RGBA8; 512² in BC1 (667 MiB at 1024²) and in BC7
  // (1,335 MiB at 1024², 334 at 512²).
  EXPECT_EQ(coat_texture_size(0, 1024, 1001, 512 * mib, render::CoatFormat::rgba8).value(), 256);
  EXPECT_EQ(coat_texture_size(0, 1024, 1001, 512 * mib, render::CoatFormat::bc1).value(), 512);
  EXPECT_EQ(coat_texture_size(0, 1024, 1001, 512 * mib, render::CoatFormat::bc7).value(), 512);
  const Result<int> refused = coat_texture_size(1024, 1024, 1001, 512 * mib, render::CoatFormat::bc1);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().message.find("1001 bc1 layers need 667 MiB"), std::string::npos)
      << refused.error().message;
}

TEST(CoatMemory, ARequestedSizeIsKeptOrRefused) {
  constexpr std::uint64_t mib = 1u << 20;
  EXPECT_EQ(coat_texture_size(128, 1024, 10, 512 * mib).value(), 128);
  const Result<int> refused = coat_texture_size(1024, 1024, 1001, 512 * mib);
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(
      refused.error().message,
      "texture size 1024: 1001 rgba8 layers need 5339 MiB, more than the 512 MiB texture memory allowed (choose "
      "a smaller texture size)");
}

}  // namespace
}  // namespace herd::scenes
