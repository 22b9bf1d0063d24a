#include "herd/anim/clip.hpp"

#include <gtest/gtest.h>

#include "contract_skeleton.hpp"

namespace herd::anim {
namespace {

Skeleton chain() { return build_skeleton(testing::chain_skeleton()).value(); }

RawClip two_channel_clip() {
  RawClip clip;
  clip.name = "wave";
  clip.duration = 2.0f;
  clip.channels.push_back({1, ChannelTarget::translation, Interpolation::linear, {0.0f, 2.0f}, {0, 0, 0, 1, 2, 3}});
  clip.channels.push_back({3, ChannelTarget::rotation, Interpolation::step, {0.0f, 1.0f}, {0, 0, 0, 2, 0, 0, 0, 1}});
  return clip;
}

TEST(Clip, BuildsTracksOverSharedArrays) {
  const Skeleton skeleton = chain();
  const Result<Clip> clip = build_clip(two_channel_clip(), skeleton);
  ASSERT_TRUE(clip) << clip.error().message;
  EXPECT_EQ(clip->name(), "wave");
  EXPECT_FLOAT_EQ(clip->duration(), 2.0f);
  EXPECT_EQ(clip->num_joints(), 5);
  ASSERT_EQ(clip->tracks().size(), 2u);
  EXPECT_EQ(clip->times().size(), 4u);
  EXPECT_EQ(clip->values().size(), 14u);
  const Track& rotation = clip->tracks()[1];
  EXPECT_EQ(rotation.joint, 3);
  EXPECT_EQ(rotation.first_key, 2u);
  EXPECT_EQ(rotation.first_value, 6u);
  // The first rotation key (0, 0, 0, 2) is normalised to (0, 0, 0, 1).
  EXPECT_FLOAT_EQ(clip->values()[9], 1.0f);
  EXPECT_EQ(clip->find_track(3, ChannelTarget::rotation), 1);
  EXPECT_EQ(clip->find_track(3, ChannelTarget::translation), -1);
}

void expect_error(const RawClip& raw, const std::string& fragment) {
  const Result<Clip> clip = build_clip(raw, chain());
  ASSERT_FALSE(clip);
  EXPECT_NE(clip.error().message.find(fragment), std::string::npos) << clip.error().message;
  EXPECT_NE(clip.error().message.find("clip 'wave'"), std::string::npos) << clip.error().message;
}

TEST(Clip, RejectsBadData) {
  RawClip raw = two_channel_clip();
  raw.duration = 0.0f;
  expect_error(raw, "duration: ");
  raw = two_channel_clip();
  raw.duration = std::numeric_limits<float>::quiet_NaN();
  expect_error(raw, "is not a positive number");
  raw = two_channel_clip();
  raw.channels[1].joint = 5;
  expect_error(raw, "channel 1: joint: 5 out of range (skeleton 'chain' has 5 joints)");
  raw = two_channel_clip();
  raw.channels[1].joint = 1;
  raw.channels[1].target = ChannelTarget::translation;
  raw.channels[1].values.resize(6);
  expect_error(raw, "channel 1: a translation is animated by an earlier channel");
  raw = two_channel_clip();
  raw.channels[0].times = {1.0f, 1.0f};
  expect_error(raw, "channel 0: times[1]: not after the previous key");
  raw = two_channel_clip();
  raw.channels[0].times = {-1.0f, 1.0f};
  expect_error(raw, "times[0]: ");
  raw = two_channel_clip();
  raw.channels[0].times = {0.0f, 3.0f};
  expect_error(raw, "times[1]: 3.000000 after the duration 2.000000");
  raw = two_channel_clip();
  raw.channels[0].times.clear();
  raw.channels[0].values.clear();
  expect_error(raw, "channel 0: times: no keys");
  raw = two_channel_clip();
  raw.channels[0].values.pop_back();
  expect_error(raw, "channel 0: values: 5 floats, expected 6 for 2 keys");
  raw = two_channel_clip();
  raw.channels[0].interpolation = Interpolation::cubic_spline;
  expect_error(raw, "values: 6 floats, expected 18 for 2 keys");
  raw = two_channel_clip();
  raw.channels[1].values[7] = 0.0f;
  expect_error(raw, "channel 1: values: key 1 is a zero quaternion");
  raw = two_channel_clip();
  raw.channels[0].values[2] = std::numeric_limits<float>::infinity();
  expect_error(raw, "channel 0: values[2]: not finite");
}

}  // namespace
}  // namespace herd::anim
