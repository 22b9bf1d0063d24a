// What `herd studio --script tests/scenes/studio/checks.txt` drew and wrote under a virtual
// display (the CTest fixture herd.studio.checks runs it into HERD_STUDIO_OUT, 960x540, coats of
// 256²): the screenshots, the saved recipe, the exported horse and the run's stats.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/render/image_io.hpp"
#include "herd/systems/horse_roll.hpp"
#include "studio_state.hpp"

namespace herd::scenes {
namespace {

const std::filesystem::path out = HERD_STUDIO_OUT;
constexpr int width = 960;
constexpr int height = 540;
// The panels' column (studio_ui.hpp's StudioLayout): the horse is drawn right of it.
constexpr int panel_width = 400;
// View texture's coat image: its window at the right edge, 300 wide; the image 280² below the
// title bar and one line of text (Dear ImGui's default style).
constexpr int coat_left = width - 300 + 8;
constexpr int coat_top = 44;
constexpr int coat_edge = 280;

anim::Image load(const std::string& name) {
  Result<anim::Image> image = render::load_image(out / name);
  EXPECT_TRUE(image.has_value()) << name << ": " << (image ? "" : image.error().message);
  if (!image) return {};
  EXPECT_EQ(image->width, width);
  EXPECT_EQ(image->height, height);
  return std::move(*image);
}

const std::uint8_t* at(const anim::Image& image, int x, int y) {
  return &image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                        static_cast<std::size_t>(x)) *
                       static_cast<std::size_t>(image.channels)];
}

int difference(const anim::Image& a, const anim::Image& b, int x, int y) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d += std::abs(at(a, x, y)[c] - at(b, x, y)[c]);
  return d;
}

// Pixels of the 3D view where `a` and `b` differ by more than `threshold` (summed over RGB).
int view_differences(const anim::Image& a, const anim::Image& b, int threshold = 24) {
  int n = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = panel_width; x < width; ++x) n += difference(a, b, x, y) > threshold ? 1 : 0;
  }
  return n;
}

// The horse's pixels: where the frame differs from the empty stage. Returns the top and bottom
// rows they reach and how many there are.
struct Silhouette {
  int top = height;
  int bottom = -1;
  int pixels = 0;
};
Silhouette silhouette(const anim::Image& frame, const anim::Image& empty) {
  Silhouette s;
  for (int y = 0; y < height; ++y) {
    for (int x = panel_width; x < width; ++x) {
      if (difference(frame, empty, x, y) <= 30) continue;
      s.top = std::min(s.top, y);
      s.bottom = std::max(s.bottom, y);
      ++s.pixels;
    }
  }
  return s;
}

bool is_bone(const std::uint8_t* p) { return p[0] >= 250 && p[1] >= 205 && p[1] <= 228 && p[2] <= 12; }

TEST(StudioWindow, LightnessChangesTheHorseAndClearGivesTheSamePictureBack) {
  const anim::Image base = load("base.png");
  const anim::Image light = load("light.png");
  const anim::Image cleared = load("cleared.png");
  EXPECT_GT(view_differences(base, light), 2000) << "a lighter coat shows on the horse";
  EXPECT_EQ(base.pixels, cleared.pixels) << "Clear takes the filter off, bit for bit";
}

// A drag's coats are previews at half size; the screenshot after it shows the full coat, the same
// picture as the value set once.
TEST(StudioWindow, AfterADragTheHorseWearsTheFullCoat) {
  const anim::Image dragged = load("dragged.png");
  const anim::Image set = load("set.png");
  EXPECT_EQ(dragged.pixels, set.pixels);
  EXPECT_GT(view_differences(dragged, load("base.png")), 2000) << "the drag changed the horse";
}

TEST(StudioWindow, ShowSkeletonDrawsTheBonesOverTheMesh) {
  const auto bones = [](const anim::Image& image) {
    int n = 0;
    for (int y = 0; y < height; ++y) {
      for (int x = panel_width; x < width; ++x) n += is_bone(at(image, x, y)) ? 1 : 0;
    }
    return n;
  };
  const anim::Image skeleton = load("skeleton.png");
  const anim::Image base = load("base.png");
  EXPECT_GT(bones(skeleton), 300);
  EXPECT_EQ(bones(base), 0);
  // The panels are drawn over it as before (the bones leave the window's framebuffer bound).
  int panel_changes = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < panel_width; ++x) panel_changes += difference(skeleton, base, x, y) > 0 ? 1 : 0;
  }
  EXPECT_EQ(panel_changes, 0);
}

TEST(StudioWindow, AHeightOfPlusTenPercentStandsTallerThanMinusTen) {
  const anim::Image empty = load("empty.png");
  const Silhouette tall = silhouette(load("tall.png"), empty);
  const Silhouette short_one = silhouette(load("short.png"), empty);
  ASSERT_GT(tall.pixels, 3000);
  ASSERT_GT(short_one.pixels, 3000);
  EXPECT_LT(tall.top + 5, short_one.top) << "the taller horse's ears are higher on screen";
  EXPECT_GT(tall.bottom - tall.top, short_one.bottom - short_one.top + 5);
  EXPECT_GT(tall.pixels, short_one.pixels);
}

TEST(StudioWindow, ViewTextureShowsTheCoatFlatBesideTheView) {
  const anim::Image shown = load("texture.png");
  Result<anim::Image> coat = render::load_image(out / "horse" / "horse.png");
  ASSERT_TRUE(coat.has_value()) << coat.error().message;
  // The mean colour of the middle of the flat coat as the window shows it, against the same part
  // of the coat the export wrote (the same coat: nothing changed it in between).
  constexpr int inset = 30;
  double shown_mean[3] = {};
  double coat_mean[3] = {};
  int shown_n = 0;
  int coat_n = 0;
  for (int y = coat_top + inset; y < coat_top + coat_edge - inset; ++y) {
    for (int x = coat_left + inset; x < coat_left + coat_edge - inset; ++x, ++shown_n) {
      for (int c = 0; c < 3; ++c) shown_mean[c] += at(shown, x, y)[c];
    }
  }
  const int lo = coat->width * inset / coat_edge;
  const int hi = coat->width * (coat_edge - inset) / coat_edge;
  for (int y = lo; y < hi; ++y) {
    for (int x = lo; x < hi; ++x, ++coat_n) {
      for (int c = 0; c < 3; ++c) coat_mean[c] += at(*coat, x, y)[c];
    }
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(shown_mean[c] / shown_n, coat_mean[c] / coat_n, 12.0) << "channel " << c;
  }
  // Where the base frame shows the stage, the coat is shown instead.
  const anim::Image base = load("base.png");
  int changed = 0;
  for (int y = coat_top; y < coat_top + coat_edge; ++y) {
    for (int x = coat_left; x < coat_left + coat_edge; ++x)
      changed += difference(shown, base, x, y) > 24 ? 1 : 0;
  }
  EXPECT_GT(changed, coat_edge * coat_edge / 2);
}

TEST(StudioWindow, TheSavedRecipeReloadsToTheSameRoll) {
  Result<StudioState> saved = StudioState::load(out / "recipe.json", 130);
  ASSERT_TRUE(saved.has_value()) << saved.error().message;
  ASSERT_TRUE(saved->set("recipe.subsystem", "bay").has_value());
  const std::string pointer = "/subsystems/0/texture_modifiers/0/lightness";
  EXPECT_EQ(*saved->roll().value(pointer), -0.3);
  Result<StudioState> edited = StudioState::builtin(130);
  ASSERT_TRUE(edited.has_value());
  ASSERT_TRUE(edited->set("recipe.subsystem", "bay").has_value());
  ASSERT_TRUE(edited->set(pointer, -0.3).has_value());
  EXPECT_EQ(systems::roll_report_json(saved->roll()), systems::roll_report_json(edited->roll()));
}

TEST(StudioWindow, TheExportedHorseIsWhatHerdInfoReads) {
  const std::filesystem::path glb = out / "horse" / "horse.glb";
  Result<anim::Model> model = anim::load_gltf(glb);
  ASSERT_TRUE(model.has_value()) << model.error().message;
  EXPECT_EQ(model->clips.size(), 1u);
  EXPECT_FALSE(model->skeleton.joints.empty());
  std::ostringstream text;
  std::ostringstream err;
  const std::vector<std::string> args = {"info", glb.string(), "--json"};
  EXPECT_EQ(cli::run(args, text, err), 0) << err.str();
  EXPECT_NE(text.str().find("\"joints\""), std::string::npos);
}

TEST(StudioWindow, TheStatsGiveTheFramesAndTheCoatsLatency) {
  std::ifstream file(out / "stats.json");
  ASSERT_TRUE(file.good());
  const nlohmann::json stats = nlohmann::json::parse(file);
  EXPECT_GT(stats["frames"].get<int>(), 10);
  EXPECT_GE(stats["coats"].get<int>(), 10) << "the drag made a coat each frame";
  EXPECT_GE(stats["preview_coats"].get<int>(), 6) << "at half size while it lasted";
  EXPECT_LE(stats["coat_latency_frames"].get<int>(), 2) << "a change shows within two frames";
  EXPECT_GT(stats["coat_frame_ms"]["median"].get<double>(), 0.0);
}

}  // namespace
}  // namespace herd::scenes
