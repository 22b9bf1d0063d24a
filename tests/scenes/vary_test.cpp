// `herd vary` (scenes/command_vary.cpp, scenes/vary.cpp, scenes/progress.cpp): the files it
// writes and what they hold, determinism, the parade's horses, and the failures that write nothing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../anim/walker_model.hpp"
#include "cli.hpp"
#include "herd/anim/foot_lock.hpp"
#include "herd/anim/gait.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/anim/horse_coat.hpp"
#include "herd/anim/horse_walk.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/anim/local_to_model_job.hpp"
#include "herd/anim/sampling_job.hpp"
#include "herd/ecs/registry.hpp"
#include "herd/systems/horse_roll.hpp"
#include "herd/systems/random.hpp"
#include "herd/systems/recipe.hpp"
#include "herd/systems/simulation.hpp"
#include "progress.hpp"
#include "run_herd.hpp"
#include "vary.hpp"

namespace herd::scenes {
namespace {

namespace fs = std::filesystem;

using cli::test_support::Outcome;
using cli::test_support::run_herd;

std::vector<std::uint8_t> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

anim::Model small_horse();

// A folder of this test's own, empty, removed afterwards.
class VaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::path(::testing::TempDir()) /
            ("herd_vary_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  // small_horse() as a GLB in this test's folder, for --model.
  std::string model_file() {
    const fs::path file = root_ / "small_horse.glb";
    if (!fs::exists(file)) {
      const Status saved = anim::save_glb(small_horse(), file);
      EXPECT_TRUE(saved.has_value()) << saved.error().message;
    }
    return file.string();
  }
  fs::path root_;
};

// --- the horse's shape and walk (vary.cpp) ---------------------------------------------------

// The built-in horse (body, rig, masks, walk) with its coat painted at 128 texels instead of
// 1024: the same model as build_horse() for everything vary does, quick enough to build in every
// test (painting the full coat takes seconds under the sanitizers).
anim::Model small_horse() { return anim::build_horse(128); }

const VaryModel& builtin_model() {
  static const VaryModel model = [] {
    Result<systems::Recipe> recipe = systems::builtin_recipe();
    EXPECT_TRUE(recipe.has_value());
    Result<VaryModel> prepared = prepare_vary_model(small_horse(), "small horse", *recipe);
    EXPECT_TRUE(prepared.has_value()) << prepared.error().message;
    return std::move(prepared).value();
  }();
  return model;
}

// Model-space matrices of every key of `clip` played as glTF plays it (absolute tracks, node rest
// values where a property has none) on the skeleton `raw`.
std::vector<std::vector<glm::mat4>> play(const anim::RawSkeleton& raw, const anim::RawClip& clip) {
  Result<anim::Skeleton> skeleton = anim::build_skeleton(raw);
  EXPECT_TRUE(skeleton.has_value());
  Result<anim::Clip> built = anim::build_clip(clip, *skeleton);
  EXPECT_TRUE(built.has_value()) << built.error().message;
  const std::size_t n = raw.joints.size();
  std::vector<std::vector<glm::mat4>> frames;
  const std::vector<float>& times = clip.channels.front().times;
  for (float t : times) {
    std::vector<anim::Transform> local(n);
    anim::SamplingJob sampling;
    sampling.clip = &*built;
    sampling.time = t;
    sampling.looping = false;
    sampling.rest = skeleton->rest_pose();
    sampling.output = local;
    EXPECT_TRUE(sampling.run());
    std::vector<glm::mat4> model(n);
    anim::LocalToModelJob to_model{skeleton->parents(), local, glm::mat4(1.0f), model};
    EXPECT_TRUE(to_model.run());
    frames.push_back(std::move(model));
  }
  return frames;
}

// Per hoof, the lowest height its sole (the bind-pose ground point below the hoof joint, skinned
// as the mesh is) reaches over the cycle.
std::vector<float> lowest_soles(const anim::RawSkeleton& raw,
                                const std::vector<std::vector<glm::mat4>>& frames) {
  std::vector<float> lowest;
  for (const char* hoof : {"hoof_fl", "hoof_fr", "hoof_hl", "hoof_hr"}) {
    const auto it = std::ranges::find(raw.joints, std::string(hoof), &anim::RawJoint::name);
    EXPECT_NE(it, raw.joints.end()) << hoof;
    const auto h = static_cast<std::size_t>(it - raw.joints.begin());
    const glm::vec3 bind = glm::vec3(glm::inverse(it->inverse_bind)[3]);
    const glm::vec4 sole(bind.x, 0.0f, bind.z, 1.0f);
    float low = 1e9f;
    for (const auto& model : frames) low = std::min(low, (model[h] * it->inverse_bind * sole).y);
    lowest.push_back(low);
  }
  return lowest;
}

anim::SkeletonModifier longer_legs() {
  anim::SkeletonModifier modifier;
  for (const char* top : {"humerus_fl", "humerus_fr", "femur_hl", "femur_hr"}) {
    modifier.scale_bone(top, glm::vec3(1.0f, 1.15f, 1.0f), true);
  }
  return modifier;
}

TEST(VaryHorse, TheWalkKeepsTheHoovesOfLongerLegsOnTheGround) {
  const VaryModel& source = builtin_model();
  Result<HorseShape> shape = shape_horse(source.skeleton, longer_legs());
  ASSERT_TRUE(shape.has_value()) << shape.error().message;
  ASSERT_GT(shape->locomotion.ground_offset, 0.05f);  // the legs really are longer
  Result<anim::RawClip> walk = horse_walk_clip(source.skeleton, source.walk, *shape);
  ASSERT_TRUE(walk.has_value()) << walk.error().message;
  ASSERT_FALSE(walk->channels.empty());
  EXPECT_EQ(walk->channels.front().times.size(), static_cast<std::size_t>(anim::walk_frames) + 1);

  anim::RawSkeleton modified = source.model.skeleton;
  for (std::size_t j = 0; j < modified.joints.size(); ++j) modified.joints[j].rest = shape->rest[j];
  for (float low : lowest_soles(modified, play(modified, *walk))) EXPECT_NEAR(low, 0.0f, 0.01f);

  // The authored clip played as it is on the longer legs would sink the hooves into the ground.
  const anim::RawClip& authored = source.model.clips[source.walk_clip];
  for (float low : lowest_soles(modified, play(modified, authored))) EXPECT_LT(low, -0.05f);
}

TEST(VaryHorse, TheStrideGrowsWithTheLegs) {
  const VaryModel& source = builtin_model();
  Result<HorseShape> plain = shape_horse(source.skeleton, anim::SkeletonModifier{});
  Result<HorseShape> longer = shape_horse(source.skeleton, longer_legs());
  ASSERT_TRUE(plain.has_value() && longer.has_value());
  auto stride = [&](const HorseShape& shape) {
    Result<anim::RawClip> walk = horse_walk_clip(source.skeleton, source.walk, shape);
    EXPECT_TRUE(walk.has_value());
    const int root = source.skeleton.find_joint("root");
    for (const anim::RawChannel& channel : walk->channels) {
      if (channel.joint == root && channel.target == anim::ChannelTarget::translation) {
        return channel.values[channel.values.size() - 1] - channel.values[2];  // last z − first z
      }
    }
    ADD_FAILURE() << "no root translation channel";
    return 0.0f;
  };
  const float plain_stride = stride(*plain);
  EXPECT_GT(plain_stride, 0.5f);
  EXPECT_NEAR(stride(*longer), plain_stride * longer->locomotion.stride_scale, 1e-4f);
  EXPECT_GT(longer->locomotion.stride_scale, 1.05f);
}

TEST(VaryHorse, UnevenLegsGiveTheRootAPitchChannel) {
  const VaryModel& source = builtin_model();
  anim::SkeletonModifier hind;
  hind.scale_bone("femur_hl", glm::vec3(1.0f, 1.1f, 1.0f))
      .scale_bone("femur_hr", glm::vec3(1.0f, 1.1f, 1.0f));
  Result<HorseShape> shape = shape_horse(source.skeleton, hind);
  ASSERT_TRUE(shape.has_value()) << shape.error().message;
  ASSERT_NE(shape->locomotion.pitch, 0.0f);
  Result<anim::RawClip> walk = horse_walk_clip(source.skeleton, source.walk, *shape);
  ASSERT_TRUE(walk.has_value());
  const int root = source.skeleton.find_joint("root");
  const bool pitched = std::ranges::any_of(walk->channels, [&](const anim::RawChannel& c) {
    return c.joint == root && c.target == anim::ChannelTarget::rotation;
  });
  EXPECT_TRUE(pitched);
  EXPECT_EQ(source.walk.find_track(root, anim::ChannelTarget::rotation), -1);  // the authored clip has none
}

TEST(VaryHorse, AnUnknownBoneIsAnError) {
  anim::SkeletonModifier modifier;
  modifier.scale_bone("wing_l", glm::vec3(2.0f));
  Result<HorseShape> shape = shape_horse(builtin_model().skeleton, modifier);
  ASSERT_FALSE(shape.has_value());
  EXPECT_NE(shape.error().message.find("wing_l"), std::string::npos) << shape.error().message;
}

TEST(VaryHorse, AModelWithoutAWalkIsRefused) {
  Result<systems::Recipe> recipe = systems::builtin_recipe();
  ASSERT_TRUE(recipe.has_value());
  anim::Model model = small_horse();
  model.clips.clear();
  Result<VaryModel> prepared = prepare_vary_model(std::move(model), "still.glb", *recipe);
  ASSERT_FALSE(prepared.has_value());
  EXPECT_EQ(prepared.error().message, "still.glb: animations: no clip to walk");
}

// --- the command ------------------------------------------------------------------------------

class VaryCommand : public VaryTest {
 protected:
  // The test-made walker of `options` as walker.glb and its recipe as walker.json in the test's
  // folder: {model, recipe}.
  std::pair<fs::path, fs::path> walker_files(const herd::testing::WalkerOptions& options) {
    const fs::path model = root_ / "walker.glb";
    EXPECT_TRUE(anim::save_glb(herd::testing::walker_model(options), model).has_value());
    const fs::path recipe = root_ / "walker.json";
    write_text(recipe, herd::testing::walker_recipe_json);
    return {model, recipe};
  }
};

TEST_F(VaryCommand, WritesEachHorseAndAReport) {
  const fs::path out = root_ / "out";
  const Outcome result = run_herd({"vary", "--count", "2", "--seed", "7", "--texture-size", "128", "--model",
                                   model_file(), "--out", out});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("herd vary: wrote 2 horses to "), std::string::npos) << result.out;
  // Not a terminal here: one plain progress line per horse.
  EXPECT_NE(result.err.find("herd vary 1/2 horse_0000 "), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("herd vary 2/2 horse_0001 "), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find('\r'), std::string::npos);

  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(out)) names.push_back(entry.path().filename().string());
  std::ranges::sort(names);
  EXPECT_EQ(names, (std::vector<std::string>{"horse_0000.glb", "horse_0000.png", "horse_0001.glb",
                                             "horse_0001.png", "report.json"}));

  std::ifstream file(out / "report.json");
  const nlohmann::json report = nlohmann::json::parse(file);
  EXPECT_EQ(report["command"], "vary");
  EXPECT_EQ(report["seed"], 7u);
  EXPECT_EQ(report["count"], 2);
  EXPECT_EQ(report["texture_size"], 128);
  EXPECT_EQ(report["model"], model_file());
  EXPECT_EQ(report["recipe"], "parade.json (built-in)");
  EXPECT_FALSE(report["renderer"].get<std::string>().empty());
  const nlohmann::json& ms = report["ms_per_variation"];
  ASSERT_EQ(ms["each"].size(), 2u);
  for (const auto& each : ms["each"]) EXPECT_GT(each.get<double>(), 0.0);
  const double a = ms["each"][0].get<double>();
  const double b = ms["each"][1].get<double>();
  EXPECT_NEAR(ms["mean"].get<double>(), (a + b) / 2.0, 1e-3);
  EXPECT_NEAR(ms["median"].get<double>(), (a + b) / 2.0, 1e-3);
  EXPECT_EQ(ms["min"].get<double>(), std::min(a, b));
  EXPECT_EQ(ms["max"].get<double>(), std::max(a, b));

  Result<systems::Recipe> recipe = systems::builtin_recipe();
  ASSERT_TRUE(recipe.has_value());
  ASSERT_EQ(report["horses"].size(), 2u);
  for (std::uint64_t i = 0; i < 2; ++i) {
    const nlohmann::json& horse = report["horses"][i];
    const systems::HorseRoll roll = systems::roll_horse(*recipe, systems::horse_seed(7, i));
    EXPECT_EQ(horse["serial"], i);
    EXPECT_EQ(horse["seed"].get<std::uint64_t>(), roll.seed);
    EXPECT_EQ(horse["subsystem"], roll.subsystem);
    EXPECT_FLOAT_EQ(horse["shape"]["height"].get<float>(), roll.shape.height);
    ASSERT_EQ(horse["values"].size(), roll.values.size());
    for (const systems::RolledValue& value : roll.values) EXPECT_EQ(horse["values"][value.path], value.value);
    EXPECT_EQ(horse["files"]["texture"], i == 0 ? "horse_0000.png" : "horse_0001.png");
    EXPECT_EQ(horse["files"]["model"], i == 0 ? "horse_0000.glb" : "horse_0001.glb");
    EXPECT_GT(horse["ms"]["total"].get<double>(), 0.0);
    EXPECT_LE(horse["ms"]["texture"].get<double>(), horse["ms"]["total"].get<double>());
    EXPECT_GT(horse["locomotion"]["stride_scale"].get<double>(), 0.5);
  }
}

TEST_F(VaryCommand, TheGlbLoadsBackWithTheRolledSkeletonTheWalkAndTheCoat) {
  const fs::path out = root_ / "out";
  const Outcome result = run_herd({"vary", "--count", "1", "--seed", "3", "--texture-size", "128", "--model",
                                   model_file(), "--out", out});
  ASSERT_EQ(result.status, 0) << result.err;

  std::vector<std::string> warnings;
  Result<anim::Model> model = anim::load_gltf(out / "horse_0000.glb", &warnings);
  ASSERT_TRUE(model.has_value()) << model.error().message;
  EXPECT_TRUE(warnings.empty()) << warnings.front();

  // The rest pose is the rolled one, and not the built-in horse's.
  Result<systems::Recipe> recipe = systems::builtin_recipe();
  ASSERT_TRUE(recipe.has_value());
  const systems::HorseRoll roll = systems::roll_horse(*recipe, systems::horse_seed(3, 0));
  ASSERT_FALSE(roll.skeleton.operations().empty());
  const VaryModel& source = builtin_model();
  Result<HorseShape> expected = shape_horse(source.skeleton, roll.skeleton);
  ASSERT_TRUE(expected.has_value());
  const anim::RawSkeleton builtin = anim::build_horse_skeleton();
  ASSERT_EQ(model->skeleton.joints.size(), builtin.joints.size());
  float largest_change = 0.0f;
  for (std::size_t j = 0; j < builtin.joints.size(); ++j) {
    const anim::Transform& rest = model->skeleton.joints[j].rest;
    EXPECT_EQ(model->skeleton.joints[j].name, builtin.joints[j].name);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(rest.translation[a], expected->rest[j].translation[a], 1e-6f) << builtin.joints[j].name;
      EXPECT_NEAR(rest.scale[a], expected->rest[j].scale[a], 1e-6f) << builtin.joints[j].name;
      largest_change =
          std::max({largest_change, std::abs(rest.translation[a] - builtin.joints[j].rest.translation[a]),
                    std::abs(rest.scale[a] - builtin.joints[j].rest.scale[a])});
    }
    // The mesh stays bound as modelled.
    EXPECT_EQ(model->skeleton.joints[j].inverse_bind, builtin.joints[j].inverse_bind);
  }
  EXPECT_GT(largest_change, 1e-3f);

  // The walk: 130 frames at walk_fps, every channel keyed at each frame and the closing key.
  ASSERT_EQ(model->clips.size(), 1u);
  const anim::RawClip& walk = model->clips[0];
  EXPECT_EQ(walk.name, "walk");
  EXPECT_EQ(std::lround(walk.duration * anim::walk_fps), anim::walk_frames);
  EXPECT_GE(walk.channels.size(), 25u);
  for (const anim::RawChannel& channel : walk.channels) {
    EXPECT_EQ(channel.times.size(), static_cast<std::size_t>(anim::walk_frames) + 1);
  }
  for (float low : lowest_soles(model->skeleton, play(model->skeleton, walk))) EXPECT_NEAR(low, 0.0f, 0.01f);

  // The coat is the PNG beside it, as the base colour; no masks.
  ASSERT_EQ(model->images.size(), 1u);
  ASSERT_EQ(model->materials.size(), 1u);
  EXPECT_EQ(model->materials[0].base_color_texture, 0);
  EXPECT_TRUE(model->masks.empty());
  Result<anim::Image> png = anim::decode_image(read_bytes(out / "horse_0000.png"), "horse_0000.png");
  ASSERT_TRUE(png.has_value()) << png.error().message;
  EXPECT_EQ(png->width, 128);
  EXPECT_EQ(png->height, 128);
  EXPECT_EQ(model->images[0].width, 128);
  EXPECT_EQ(model->images[0].pixels, png->pixels);
}

TEST_F(VaryCommand, TheSameSeedGivesTheSameBytesAndAnotherSeedOtherCoats) {
  const std::string model = model_file();
  auto vary = [&](const std::string& seed, const std::string& folder) {
    const Outcome result = run_herd({"vary", "--count", "2", "--seed", seed, "--texture-size", "128",
                                     "--model", model, "--out", root_ / folder});
    EXPECT_EQ(result.status, 0) << result.err;
  };
  vary("11", "a");
  vary("11", "b");
  vary("12", "c");
  for (const char* file : {"horse_0000.png", "horse_0001.png", "horse_0000.glb", "horse_0001.glb"}) {
    const std::vector<std::uint8_t> a = read_bytes(root_ / "a" / file);
    ASSERT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, read_bytes(root_ / "b" / file)) << file;
    EXPECT_NE(a, read_bytes(root_ / "c" / file)) << file;
  }
  EXPECT_NE(read_bytes(root_ / "a" / "horse_0000.png"), read_bytes(root_ / "a" / "horse_0001.png"));
}

// --mask-scale 2: the procedural masks at half the coat's size. The same horses with coats that
// differ only along the masks' edges, and the report says so.
TEST_F(VaryCommand, AMaskScaleMakesTheSameHorsesWithSofterMaskEdges) {
  const std::string model = model_file();
  auto vary = [&](const std::string& scale, const std::string& folder) {
    const Outcome result = run_herd({"vary", "--count", "3", "--seed", "11", "--texture-size", "128",
                                     "--mask-scale", scale, "--model", model, "--out", root_ / folder});
    EXPECT_EQ(result.status, 0) << result.err;
  };
  vary("1", "full");
  vary("2", "half");
  std::ifstream file(root_ / "half" / "report.json");
  EXPECT_EQ(nlohmann::json::parse(file)["mask_scale"], 2);
  int changed = 0;
  for (const char* name : {"horse_0000.png", "horse_0001.png", "horse_0002.png"}) {
    auto full = anim::decode_image(read_bytes(root_ / "full" / name), name);
    auto half = anim::decode_image(read_bytes(root_ / "half" / name), name);
    ASSERT_TRUE(full && half) << name;
    ASSERT_EQ(full->pixels.size(), half->pixels.size());
    std::size_t far = 0;
    for (std::size_t i = 0; i < full->pixels.size(); ++i)
      far += std::abs(full->pixels[i] - half->pixels[i]) > 32 ? 1 : 0;
    EXPECT_LT(far, full->pixels.size() / 20) << name;  // edges move, coats stay
    changed += full->pixels != half->pixels ? 1 : 0;
  }
  EXPECT_GE(changed, 1);  // at least one of the three has procedural masks
}

// --coat-format bc1 (bc7): the same lossless PNGs, and the report gives each coat's PSNR as a
// live horse would keep it, within the bounds (BC1 ≥ 34 dB, BC7 ≥ 42 dB).
TEST_F(VaryCommand, ACoatFormatReportsThePsnrItWouldHave) {
  const std::string model = model_file();
  auto vary = [&](const std::string& format) {
    const Outcome result = run_herd({"vary", "--count", "2", "--seed", "4", "--texture-size", "128",
                                     "--coat-format", format, "--model", model, "--out", root_ / format});
    EXPECT_EQ(result.status, 0) << result.err;
    std::ifstream file(root_ / format / "report.json");
    return nlohmann::json::parse(file);
  };
  const nlohmann::json plain = vary("rgba8");
  EXPECT_EQ(plain["coat_format"], "rgba8");
  EXPECT_FALSE(plain.contains("coat_psnr_db"));
  EXPECT_FALSE(plain["horses"][0].contains("coat_psnr_db"));
  for (const auto& [format, bound] : {std::pair{"bc1", 34.0}, std::pair{"bc7", 42.0}}) {
    SCOPED_TRACE(format);
    const nlohmann::json report = vary(format);
    EXPECT_EQ(report["coat_format"], format);
    ASSERT_EQ(report["horses"].size(), 2u);
    for (const nlohmann::json& horse : report["horses"]) {
      const double psnr = horse["coat_psnr_db"].get<double>();
      EXPECT_GE(psnr, bound);
      EXPECT_LT(psnr, 99.0) << "an encoded coat is not lossless";
    }
    EXPECT_GE(report["coat_psnr_db"]["min"].get<double>(), bound);
    for (const char* name : {"horse_0000.png", "horse_0001.png"}) {
      EXPECT_EQ(read_bytes(root_ / format / name), read_bytes(root_ / "rgba8" / name)) << name;
    }
  }
}

TEST_F(VaryCommand, TheHorsesAreTheParadesHorsesOfTheSeed) {
  const Outcome result = run_herd({"vary", "--count", "3", "--seed", "5", "--texture-size", "64", "--model",
                                   model_file(), "--out", root_ / "out"});
  ASSERT_EQ(result.status, 0) << result.err;
  std::ifstream file(root_ / "out" / "report.json");
  const nlohmann::json report = nlohmann::json::parse(file);

  systems::SceneConfig scene;
  scene.seed = 5;
  Result<systems::Simulation> simulation = systems::Simulation::create_builtin(scene);
  ASSERT_TRUE(simulation.has_value()) << simulation.error().message;
  ecs::Registry registry;
  simulation->spawn(registry, 3);
  std::size_t seen = 0;
  registry.view<systems::VariationComponent>().each([&](auto, const systems::VariationComponent& variation) {
    ASSERT_LT(variation.serial, 3u);
    const nlohmann::json& horse = report["horses"][variation.serial];
    EXPECT_EQ(horse["seed"].get<std::uint64_t>(), variation.seed);
    EXPECT_EQ(horse["subsystem"], variation.subsystem);
    ++seen;
  });
  EXPECT_EQ(seen, 3u);
}

TEST_F(VaryCommand, DefaultsAreTheParadesSeedAndTheBuiltInHorse) {
  const Outcome result = run_herd({"vary", "--count", "1", "--texture-size", "32", "--out", root_ / "out"});
  ASSERT_EQ(result.status, 0) << result.err;
  std::ifstream file(root_ / "out" / "report.json");
  const nlohmann::json report = nlohmann::json::parse(file);
  EXPECT_EQ(report["seed"], systems::SceneConfig{}.seed);
  EXPECT_EQ(report["model"], "built-in horse");
  EXPECT_EQ(report["clip"], "walk");
  EXPECT_EQ(report["texture_size"], 32);
  Result<anim::Model> model = anim::load_gltf(root_ / "out" / "horse_0000.glb");
  ASSERT_TRUE(model.has_value()) << model.error().message;
  ASSERT_EQ(model->images.size(), 1u);
  EXPECT_EQ(model->images[0].width, 32);
  EXPECT_EQ(model->skeleton.joints.size(), 48u);
}

// Every failure: the status, one line naming what is wrong, and no output folder.
void expect_failure(const Outcome& result, int status, const std::string& start, const std::string& reason,
                    const fs::path& out) {
  EXPECT_EQ(result.status, status);
  EXPECT_EQ(result.err.rfind(start, 0), 0u) << result.err;
  EXPECT_NE(result.err.find(reason), std::string::npos) << result.err;
  EXPECT_EQ(std::ranges::count(result.err, '\n'), 1) << result.err;
  EXPECT_EQ(result.err.back(), '\n');
  EXPECT_TRUE(result.out.empty()) << result.out;
  EXPECT_FALSE(fs::exists(out)) << out;
}

TEST_F(VaryCommand, ABadRecipeIsOneLineAndWritesNothing) {
  const fs::path out = root_ / "out";
  write_text(root_ / "broken.json", "{\"version\": 1,\n  \"name\": }");
  const std::string broken = (root_ / "broken.json").string();
  expect_failure(run_herd({"vary", "--count", "2", "--recipe", broken, "--out", out}), 1,
                 "herd vary: " + broken + ":2:", "parse error", out);

  std::string json(systems::builtin_recipe_json());
  const std::string mask = "\"coat\"";
  ASSERT_NE(json.find(mask), std::string::npos);
  json.replace(json.find(mask), mask.size(), "\"saddle\"");
  write_text(root_ / "saddle.json", json);
  const std::string saddle = (root_ / "saddle.json").string();
  expect_failure(
      run_herd({"vary", "--count", "2", "--recipe", saddle, "--model", model_file(), "--out", out}), 1,
      "herd vary: " + saddle + ": /subsystems/", "unknown mask 'saddle'", out);

  const std::string none = (root_ / "none.json").string();
  expect_failure(run_herd({"vary", "--count", "2", "--recipe", none, "--out", out}), 1,
                 "herd vary: " + none + ": cannot read", "", out);
}

TEST_F(VaryCommand, RecipeMaskFilesAreReadAndABadOneIsOneLineAndWritesNothing) {
  const fs::path out = root_ / "out";
  // The built-in recipe with its first body filter also restricted to a mask from a file.
  std::string json(systems::builtin_recipe_json());
  const std::string masks = "\"masks\": [\"coat\"]";
  ASSERT_NE(json.find(masks), std::string::npos);
  json.replace(json.find(masks), masks.size(), "\"masks\": [\"coat\", \"belly\"]");
  json.replace(json.find('{'), 1, "{\"image_masks\": {\"belly\": \"masks/belly.png\"},");
  fs::create_directories(root_ / "recipes" / "masks");
  write_text(root_ / "recipes" / "belly.json", json);
  const std::string recipe = (root_ / "recipes" / "belly.json").string();
  const std::string mask = (root_ / "recipes" / "masks" / "belly.png").string();
  const auto vary = [&] {
    return run_herd({"vary", "--count", "1", "--texture-size", "64", "--recipe", recipe, "--model",
                     model_file(), "--out", out.string()});
  };
  expect_failure(vary(), 1, "herd vary: " + recipe + ": /image_masks/belly: " + mask + ": ", "no such file",
                 out);
  const auto write_mask = [&](int size, int channels) {
    anim::Image image{"belly", size, size, channels, {}};
    image.pixels.assign(std::size_t(size) * std::size_t(size) * std::size_t(channels), 255);
    auto png = anim::encode_png(image);
    ASSERT_TRUE(png.has_value()) << png.error().message;
    std::ofstream file(mask, std::ios::binary);
    file.write(reinterpret_cast<const char*>(png->data()), static_cast<std::streamsize>(png->size()));
  };
  write_mask(32, 1);  // the small horse's coat is 128²
  expect_failure(vary(), 1, "herd vary: " + recipe + ": /image_masks/belly: " + mask + ": ",
                 "32x32, the base coat is 128x128", out);
  write_mask(128, 3);
  expect_failure(vary(), 1, "herd vary: " + recipe + ": /image_masks/belly: " + mask + ": ", "3 channels",
                 out);
  write_mask(128, 1);
  const Outcome good = vary();
  ASSERT_EQ(good.status, 0) << good.err;
  EXPECT_TRUE(fs::exists(out / "horse_0000.png"));
}

TEST_F(VaryCommand, AModelWithNoTextureVariesAFlatCoatOfItsBaseColour) {
  // The small horse with its texture taken away: a chestnut base colour factor only.
  anim::Model plain = small_horse();
  plain.images.clear();
  for (anim::Material& material : plain.materials) {
    material.base_color_texture = -1;
    material.base_color = glm::vec4(0.45f, 0.18f, 0.06f, 1.0f);
  }
  ASSERT_TRUE(anim::save_glb(plain, root_ / "plain.glb").has_value());
  const fs::path out = root_ / "out";
  const Outcome result = run_herd({"vary", "--count", "3", "--seed", "4", "--texture-size", "64", "--model",
                                   (root_ / "plain.glb").string(), "--out", out.string()});
  ASSERT_EQ(result.status, 0) << result.err;
  std::vector<std::uint64_t> hashes;
  for (int i = 0; i < 3; ++i) {
    Result<anim::Model> horse = anim::load_gltf(out / ("horse_000" + std::to_string(i) + ".glb"));
    ASSERT_TRUE(horse.has_value()) << horse.error().message;
    // The coat is the GLB's texture, and the factor is not applied over it again.
    ASSERT_EQ(horse->images.size(), 1u);
    EXPECT_EQ(horse->images[0].width, 64);
    for (const anim::Material& material : horse->materials) EXPECT_EQ(material.base_color, glm::vec4(1.0f));
    std::uint64_t h = 1469598103934665603ULL;
    for (std::uint8_t b : horse->images[0].pixels) h = (h ^ b) * 1099511628211ULL;
    hashes.push_back(h);
  }
  std::ranges::sort(hashes);
  EXPECT_EQ(std::ranges::unique(hashes).begin(), hashes.end()) << "the three coats should differ";
}

TEST_F(VaryCommand, ABadModelIsOneLineAndWritesNothing) {
  const fs::path out = root_ / "out";
  write_text(root_ / "corrupt.glb", "glTFnot a binary glTF at all");
  const std::string corrupt = (root_ / "corrupt.glb").string();
  expect_failure(run_herd({"vary", "--count", "2", "--model", corrupt, "--out", out}), 1,
                 "herd vary: " + corrupt + ": ", "GLB version", out);
  const std::string missing = (root_ / "missing.glb").string();
  expect_failure(run_herd({"vary", "--count", "2", "--model", missing, "--out", out}), 1,
                 "herd vary: " + missing + ": ", "cannot open", out);

  // A good glTF that is not a walking horse.
  anim::Model still = small_horse();
  still.clips.clear();
  ASSERT_TRUE(anim::save_glb(still, root_ / "still.glb").has_value());
  const std::string still_file = (root_ / "still.glb").string();
  expect_failure(run_herd({"vary", "--count", "2", "--model", still_file, "--out", out}), 1,
                 "herd vary: " + still_file + ": animations: ", "walk", out);
}

TEST_F(VaryCommand, UsageErrorsExitTwoAndWriteNothing) {
  const fs::path out = root_ / "out";
  expect_failure(run_herd({"vary", "--count", "0", "--out", out}), 2, "herd vary: --count: ", "got '0'", out);
  expect_failure(run_herd({"vary", "--count", "two", "--out", out}), 2, "herd vary: --count: ", "got 'two'",
                 out);
  expect_failure(run_herd({"vary", "--out", out}), 2, "herd vary: --count is required", "", out);
  expect_failure(run_herd({"vary", "--count", "1"}), 2, "herd vary: --out is required", "", out);
  expect_failure(run_herd({"vary", "--count", "1", "--seed", "-1", "--out", out}), 2,
                 "herd vary: --seed: ", "got '-1'", out);
  expect_failure(run_herd({"vary", "--count", "1", "--texture-size", "0", "--out", out}), 2,
                 "herd vary: --texture-size: ", "got '0'", out);
  expect_failure(run_herd({"vary", "--count", "1", "--mask-scale", "3", "--out", out}), 2,
                 "herd vary: --mask-scale: expected 1, 2 or 4", "got '3'", out);
  expect_failure(run_herd({"vary", "--count", "1", "--coat-format", "BC1", "--out", out}), 2,
                 "herd vary: --coat-format: expected rgba8, bc1 or bc7", "got 'BC1'", out);
  // Within the parser's range, beyond what GL allows (llvmpipe and today's GPUs stop at 32768).
  expect_failure(
      run_herd({"vary", "--count", "1", "--texture-size", "65536", "--model", model_file(), "--out", out}), 2,
      "herd vary: --texture-size: expected a power of two from 16 to 4096, got '65536'", "", out);
}

TEST_F(VaryCommand, AnOutputFolderThatCannotBeMadeIsAnError) {
  write_text(root_ / "file", "not a folder");
  const fs::path out = root_ / "file" / "out";
  expect_failure(
      run_herd({"vary", "--count", "1", "--texture-size", "32", "--model", model_file(), "--out", out}), 1,
      "herd vary: " + out.string() + ": cannot make the folder", "", out);
}

TEST_F(VaryCommand, HelpNamesEveryFlag) {
  const Outcome result = run_herd({"vary", "--help"});
  EXPECT_EQ(result.status, 0);
  for (const char* flag :
       {"--count N", "--seed S", "--model FILE.glb", "--recipe FILE.json", "--texture-size PX",
        "--mask-scale N", "--coat-format rgba8|bc1|bc7", "--out DIR"}) {
    EXPECT_NE(result.out.find(flag), std::string::npos) << flag;
  }
}

// --- the progress bar -------------------------------------------------------------------------

TEST_F(VaryCommand, AnInPlaceWalkerInCentimetresWithTwoMeshesVaries) {
  const auto [model, recipe] = walker_files({.unit = 100.0f, .two_meshes = true});
  const fs::path out = root_ / "out";
  const Outcome result = run_herd({"vary", "--count", "2", "--texture-size", "64", "--model", model.string(),
                                   "--recipe", recipe.string(), "--out", out.string()});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("walks its clip 'Trot cycle'"), std::string::npos) << result.out;
  for (const char* file : {"horse_0000.glb", "horse_0001.glb"}) {
    Result<anim::Model> varied = anim::load_gltf(out / file);
    ASSERT_TRUE(varied.has_value()) << varied.error().message;
    EXPECT_EQ(varied->meshes.size(), 2u);
    ASSERT_EQ(varied->clips.size(), 1u);
    // Still a walk in place at the walker's pace (its legs swing by translation, so their length
    // does not change its stride), its paws' boxes on the ground.
    const anim::Skeleton skeleton = anim::build_skeleton(varied->skeleton).value();
    const anim::Clip clip = anim::build_clip(varied->clips[0], skeleton).value();
    const anim::Gait gait = anim::analyse_gait(*varied, skeleton, clip).value();
    EXPECT_FALSE(gait.root_motion) << file;
    EXPECT_NEAR(gait.speed, 100.0f * herd::testing::walker_speed, 2.0f) << file;
    EXPECT_NEAR(gait.ground, 0.0f, 0.5f) << file;
  }
}

// Two meshes with a texture each: both textures share one coat (an atlas of two cells a row),
// and both are varied.
TEST_F(VaryCommand, TwoTexturesOnOneSkinAreBothVaried) {
  const auto [model, recipe] = walker_files({.unit = 100.0f, .two_meshes = true, .two_textures = true});
  const fs::path out = root_ / "out";
  const Outcome result = run_herd({"vary", "--count", "3", "--texture-size", "64", "--model", model.string(),
                                   "--recipe", recipe.string(), "--out", out.string()});
  ASSERT_EQ(result.status, 0) << result.err;
  std::vector<anim::Image> coats;
  for (const char* stem : {"horse_0000", "horse_0001", "horse_0002"}) {
    Result<anim::Model> varied = anim::load_gltf(out / (std::string(stem) + ".glb"));
    ASSERT_TRUE(varied.has_value()) << varied.error().message;
    EXPECT_EQ(varied->meshes.size(), 2u);
    ASSERT_EQ(varied->images.size(), 1u) << stem;  // one coat for both meshes
    for (const anim::Material& material : varied->materials)
      EXPECT_EQ(material.base_color_texture, 0) << stem;
    for (const glm::vec2& uv : varied->meshes[1].primitives[0].uvs)
      EXPECT_GE(uv.x, 0.5f) << stem;  // legs: right
    Result<anim::Image> png = anim::decode_image(read_bytes(out / (std::string(stem) + ".png")), stem);
    ASSERT_TRUE(png.has_value()) << png.error().message;
    coats.push_back(std::move(*png));
  }
  // Horses differ in the body's cell (top left) and in the legs' (top right).
  const auto cell_difference = [&](const anim::Image& a, const anim::Image& b, int x0) {
    long sum = 0;
    for (int y = 0; y < a.height / 2; ++y) {
      for (int x = x0; x < x0 + a.width / 2; ++x) {
        for (int c = 0; c < 3; ++c) {
          const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(a.width) +
                                 static_cast<std::size_t>(x)) *
                                    static_cast<std::size_t>(a.channels) +
                                static_cast<std::size_t>(c);
          sum += std::abs(static_cast<int>(a.pixels[i]) - static_cast<int>(b.pixels[i]));
        }
      }
    }
    return sum;
  };
  for (const int x0 : {0, 32}) {
    EXPECT_GT(std::max(cell_difference(coats[0], coats[1], x0), cell_difference(coats[0], coats[2], x0)),
              1000)
        << x0;
  }
}

TEST_F(VaryCommand, AClipThatIsNotThereListsTheClipsAndWritesNothing) {
  const fs::path out = root_ / "out";
  const Outcome result =
      run_herd({"vary", "--count", "1", "--model", model_file(), "--clip", "trot", "--out", out.string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err, "herd vary: " + model_file() + ": animations: no clip 'trot' (the clips: 'walk')\n");
  EXPECT_FALSE(fs::exists(out));
}

#ifdef HERD_FOX_MODEL
TEST_F(VaryCommand, TheFoxVariesItsChosenClip) {
  const fs::path out = root_ / "out";
  const Outcome result =
      run_herd({"vary", "--count", "1", "--texture-size", "64", "--model", HERD_FOX_MODEL, "--recipe",
                HERD_SOURCE_DIR "/systems/recipes/fox.json", "--clip", "Run", "--out", out.string()});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("walks its clip 'Run'"), std::string::npos) << result.out;
  Result<anim::Model> varied = anim::load_gltf(out / "horse_0000.glb");
  ASSERT_TRUE(varied.has_value()) << varied.error().message;
  ASSERT_EQ(varied->clips.size(), 1u);
  EXPECT_EQ(varied->clips[0].name, "Run");
}

// The fox's GLBs carry the walk herd walks: its paws held on the ground, against the clip as
// authored, which --no-foot-lock keeps.
TEST_F(VaryCommand, TheFoxsGlbsWalkWithTheirPawsHeld) {
  const auto vary = [&](bool lock) {
    const fs::path out = root_ / (lock ? "locked" : "as_authored");
    std::vector<std::string> args = {
        "vary",           "--count",   "1",
        "--texture-size", "64",        "--model",
        HERD_FOX_MODEL,   "--recipe",  HERD_SOURCE_DIR "/systems/recipes/fox.json",
        "--out",          out.string()};
    if (!lock) args.push_back("--no-foot-lock");
    const Outcome result = run_herd(args);
    EXPECT_EQ(result.status, 0) << result.err;
    std::ifstream in(out / "report.json");
    const nlohmann::json report = nlohmann::json::parse(in);
    EXPECT_EQ(report["walk"]["locked"], lock);
    Result<anim::Model> varied = anim::load_gltf(out / "horse_0000.glb");
    EXPECT_TRUE(varied.has_value()) << varied.error().message;
    const anim::Skeleton skeleton = anim::build_skeleton(varied->skeleton).value();
    const anim::Clip clip = anim::build_clip(varied->clips[0], skeleton).value();
    const anim::Gait gait = anim::analyse_gait(*varied, skeleton, clip).value();
    return anim::contact_sliding(skeleton, clip, gait);  // centimetres, the fox's units
  };
  const float locked = vary(true);
  const float authored = vary(false);
  EXPECT_LT(locked, 2.0f);
  EXPECT_GT(authored, 4.0f);
}
#endif

TEST(ProgressLine, ShowsBarCountsAndTimeLeft) {
  const std::string line = progress_line("herd vary", 3, 10, 4.2, 80);
  EXPECT_EQ(line.rfind("herd vary [", 0), 0u) << line;
  EXPECT_NE(line.find(" 3/10  30%  4.2 s, about 9.8 s left"), std::string::npos) << line;
  EXPECT_LE(line.size(), 79u) << line;
  const auto bar_of = [](const std::string& text) {
    const std::size_t open = text.find('[');
    return text.substr(open + 1, text.find(']') - open - 1);
  };
  const std::string bar = bar_of(line);
  EXPECT_GE(bar.size(), 20u);
  EXPECT_EQ(std::ranges::count(bar, '#'), static_cast<long>(bar.size() * 3 / 10));
  EXPECT_EQ(std::ranges::count(bar, '#') + std::ranges::count(bar, '-'), static_cast<long>(bar.size()));
  // The bar keeps its width whether or not an estimate follows it.
  EXPECT_EQ(bar_of(progress_line("herd vary", 0, 10, 0.0, 80)).size(), bar.size());
  EXPECT_EQ(bar_of(progress_line("herd vary", 10, 10, 4.9, 80)), std::string(bar.size(), '#'));
}

TEST(ProgressLine, NarrowTerminalsDropTheEstimateThenTheBar) {
  const std::string medium = progress_line("herd vary", 3, 10, 4.2, 50);
  EXPECT_NE(medium.find('['), std::string::npos) << medium;
  EXPECT_EQ(medium.find("left"), std::string::npos) << medium;
  EXPECT_LE(medium.size(), 49u);
  const std::string narrow = progress_line("herd vary", 3, 10, 4.2, 30);
  EXPECT_EQ(narrow.find('['), std::string::npos) << narrow;
  EXPECT_LE(narrow.size(), 29u);
  EXPECT_EQ(progress_line("x", 10, 10, 75.0, 80).find("left"), std::string::npos);
  EXPECT_NE(progress_line("x", 10, 10, 75.0, 80).find("10/10 100%  1:15 min"), std::string::npos);
}

TEST(Progress, PlainStyleWritesOneLinePerStep) {
  std::ostringstream out;
  {
    Progress progress(out, "herd vary", 2, ProgressStyle::plain);
    progress.step("horse_0000 bay");
    progress.step();
    EXPECT_EQ(progress.done(), 2u);
  }
  EXPECT_EQ(out.str(), "herd vary 1/2 horse_0000 bay\nherd vary 2/2\n");
}

TEST(Progress, TerminalStyleRedrawsOneLine) {
  std::ostringstream out;
  {
    Progress progress(out, "herd vary", 2, ProgressStyle::terminal, 60);
    progress.step("ignored");
    progress.step();
    progress.finish();
    progress.finish();
  }
  const std::string text = out.str();
  EXPECT_EQ(std::ranges::count(text, '\r'), 3);  // the empty bar, then one per step
  EXPECT_EQ(std::ranges::count(text, '\n'), 1);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("2/2 100%"), std::string::npos) << text;
  EXPECT_EQ(text.find("ignored"), std::string::npos);
}

TEST(Progress, NoneStyleWritesNothing) {
  std::ostringstream out;
  {
    Progress progress(out, "herd vary", 2, ProgressStyle::none);
    progress.step("a");
  }
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace herd::scenes
