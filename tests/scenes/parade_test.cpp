#include "parade.hpp"

#include <gtest/gtest.h>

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
#include "coat_memory.hpp"
#include "frame_image.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/systems/recipe.hpp"
#include "parade_report.hpp"
#include "run_herd.hpp"

namespace herd::scenes {
namespace {

// Small enough for the sanitizer build: 320x180 frames, 128² coats, three horses.
ParadeOptions small_options(std::uint64_t seed = 7) {
  ParadeOptions options;
  options.display = DisplayMode::headless;
  options.horses = 3;
  options.seed = seed;
  options.size = {320, 180};
  options.texture_size = 128;
  return options;
}

std::unique_ptr<Parade> make(const ParadeOptions& options, render::Logger& logger) {
  Result<std::unique_ptr<Parade>> parade = Parade::create(options, logger);
  EXPECT_TRUE(parade.has_value()) << parade.error().message;
  return parade ? std::move(parade).value() : nullptr;
}

// The frame hashes of `frames` steps.
std::vector<std::uint64_t> hashes(Parade& parade, int frames) {
  std::vector<std::uint64_t> out;
  for (int i = 0; i < frames; ++i) {
    Result<FrameTimings> step = parade.step();
    EXPECT_TRUE(step.has_value()) << step.error().message;
    out.push_back(frame_hash(parade.last_frame()));
  }
  return out;
}

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("herd_parade_test_" + name + "_" +
               std::to_string(::testing::UnitTest::GetInstance()->random_seed()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

void write_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

TEST(ParadeCommand, TheSizeIsWidthByHeight) {
  // Parsed and checked on the command line (command_parade.cpp): exit 2.
  for (const char* bad : {"", "1280", "x720", "1280x", "12a0x720", "1280x720x3"}) {
    const cli::test_support::Outcome result =
        cli::test_support::run_herd({"parade", "--headless", "--frames", "1", "--size", bad});
    EXPECT_EQ(result.status, 2) << bad;
    EXPECT_EQ(result.err, "herd parade: --size: size '" + std::string(bad) +
                              "': expected WxH, e.g. 1280x720 (see 'herd parade --help')\n");
  }
  const cli::test_support::Outcome negative =
      cli::test_support::run_herd({"parade", "--headless", "--frames", "1", "--size", "-5x10"});
  EXPECT_EQ(negative.status, 2);
  EXPECT_EQ(negative.err,
            "herd parade: --size: size -5x10: each side must be 1 to 16384 (see 'herd parade --help')\n");
}

TEST(FrameTimeHistogram, QuantilesWithinHalfAPercentOfTheExactOnes) {
  FrameTimeHistogram histogram;
  std::vector<double> values;
  for (int i = 1; i <= 1000; ++i) {
    const double v = 5.0 + 40.0 * std::fmod(i * 0.618034, 1.0);  // scattered over [5, 45)
    values.push_back(v);
    histogram.add(v);
  }
  std::sort(values.begin(), values.end());
  EXPECT_EQ(histogram.count(), 1000u);
  EXPECT_NEAR(histogram.quantile(0.5), values[499], values[499] * 0.005);
  EXPECT_NEAR(histogram.quantile(0.99), values[989], values[989] * 0.005);
  EXPECT_DOUBLE_EQ(histogram.min(), values.front());
  EXPECT_DOUBLE_EQ(histogram.max(), values.back());
  EXPECT_DOUBLE_EQ(histogram.quantile(1.0), values.back());
  EXPECT_EQ(FrameTimeHistogram{}.quantile(0.5), 0.0);
}

TEST(FrameHash, OnePixelChangesIt) {
  anim::Image image{"frame", 4, 2, 4, std::vector<std::uint8_t>(32, 9)};
  const std::uint64_t before = frame_hash(image);
  EXPECT_EQ(frame_hash(image), before);
  image.pixels[13] = 10;
  EXPECT_NE(frame_hash(image), before);
}

TEST(Parade, SameSeedGivesTheSameFramesTwice) {
  render::NullLogger logger;
  std::vector<std::uint64_t> first;
  std::vector<std::uint64_t> second;
  {
    auto parade = make(small_options(7), logger);
    ASSERT_TRUE(parade);
    first = hashes(*parade, 4);
  }
  {
    auto parade = make(small_options(7), logger);
    ASSERT_TRUE(parade);
    second = hashes(*parade, 4);
  }
  EXPECT_EQ(first, second);
  // And the horses move: consecutive frames differ.
  EXPECT_NE(first.front(), first.back());
}

TEST(Parade, DifferentSeedsGiveDifferentFrames) {
  render::NullLogger logger;
  auto a = make(small_options(7), logger);
  auto b = make(small_options(8), logger);
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(a->step().has_value());
  ASSERT_TRUE(b->step().has_value());
  EXPECT_NE(frame_hash(a->last_frame()), frame_hash(b->last_frame()));
}

TEST(Parade, CoatsChangeTheFrame) {
  // Variations off: every horse shows the base coat, and nothing is generated.
  render::NullLogger logger;
  ParadeOptions off = small_options(7);
  off.variations = false;
  auto plain = make(off, logger);
  auto varied = make(small_options(7), logger);
  ASSERT_TRUE(plain && varied);
  ASSERT_TRUE(plain->step().has_value());
  ASSERT_TRUE(varied->step().has_value());
  EXPECT_EQ(plain->counters().variations_generated, 0u);
  EXPECT_EQ(varied->counters().generated, 3u);  // the warm start: one coat per horse
  EXPECT_EQ(varied->counters().pending, 0u);
  EXPECT_NE(frame_hash(plain->last_frame()), frame_hash(varied->last_frame()));
}

TEST(Parade, RecyclingHappensAndTheStatsAddUp) {
  render::MemoryLogger logger;
  ParadeOptions options = small_options(11);
  // 1.33 seconds of walking per frame (the walk goes about 1.48 m/s): the 24 m scene takes a
  // horse about 12 frames.
  options.time_scale = 40.0;
  options.budget.max_per_frame = 1;
  options.budget.lookahead = 2;
  options.capture = false;  // no readback needed here
  auto parade = make(options, logger);
  ASSERT_TRUE(parade);
  const ParadeCounters warm = parade->counters();
  EXPECT_EQ(warm.generated, 3u) << "the warm start: one coat per horse";
  constexpr int frames = 40;
  std::uint64_t recycled = 0;
  std::uint64_t finished = 0;
  for (int i = 0; i < frames; ++i) {
    Result<FrameTimings> step = parade->step();
    ASSERT_TRUE(step.has_value()) << step.error().message;
    EXPECT_LE(step->variation.generations(), options.budget.max_per_frame) << "frame " << i;
    EXPECT_LE(step->variation.steps, options.budget.steps_per_frame) << "frame " << i;
    EXPECT_GE(step->total_ms, step->simulation_ms + step->variation_ms);
    recycled += step->recycled;
    finished += static_cast<std::uint64_t>(step->variation.generated + step->variation.pregenerated);
  }
  const ParadeCounters c = parade->counters();
  EXPECT_EQ(c.frames, static_cast<std::uint64_t>(frames));
  EXPECT_GE(c.recycles, 3u) << "every horse should have crossed the edge at least once";
  EXPECT_EQ(c.recycles, recycled);
  EXPECT_EQ(c.variations_generated, c.generated + c.pregenerated);
  EXPECT_EQ(c.variations_generated, warm.variations_generated + finished);
  // Every horse that ever existed got its coat from a generation or the lookahead, or waits.
  EXPECT_EQ(c.generated + c.lookahead_hits + c.pending, 3u + c.recycles);
  EXPECT_GT(c.lookahead_hits, 0u) << "recycled horses should find their coat made ahead";
  EXPECT_EQ(c.failed, 0u);
  const ParadeStats stats = parade->stats();
  EXPECT_EQ(stats.frames, static_cast<std::uint64_t>(frames));
  EXPECT_GT(stats.frame_ms_median, 0.0);
  EXPECT_GE(stats.frame_ms_p99, stats.frame_ms_median);
  EXPECT_GE(stats.frame_ms_max, stats.frame_ms_p99);
  // Three horses and the base layer in each class (128², 64², 32²).
  EXPECT_EQ(stats.texture_array_bytes, 4u * (render::coat_bytes(128, render::CoatFormat::rgba8) +
                                             render::coat_bytes(64, render::CoatFormat::rgba8) +
                                             render::coat_bytes(32, render::CoatFormat::rgba8)));
  EXPECT_EQ(stats.texture_bytes, stats.texture_array_bytes + stats.resource_bytes);
  EXPECT_EQ(stats.resource_bytes, stats.resources.assigned.bytes + stats.resources.intermediate.bytes +
                                      stats.resources.idle.bytes + stats.resources.free_stack.bytes);
  EXPECT_GE(stats.resource_bytes_peak, stats.resource_bytes);
  EXPECT_GT(stats.resources.hits, 0u) << "recycled coats should reuse pooled targets";
  EXPECT_EQ(logger.count(render::LogLevel::warning), 0u);

  const nlohmann::json report = nlohmann::json::parse(parade_report_json(*parade));
  EXPECT_EQ(report["frames"], frames);
  EXPECT_EQ(report["recycles"], c.recycles);
  EXPECT_EQ(report["variations_generated"], c.variations_generated);
  EXPECT_EQ(report["texture_memory"]["total_bytes"], stats.texture_bytes);
  EXPECT_EQ(report["options"]["horses"], 3);
  EXPECT_EQ(report["options"]["clip"], "walk");
  EXPECT_FALSE(report["renderer"]["renderer"].get<std::string>().empty());
}

TEST(Parade, ABadRecipeIsAnErrorNamingTheFile) {
  render::NullLogger logger;
  TempDir dir("recipe");
  const std::filesystem::path broken = dir.path() / "broken.json";
  write_file(broken, "{\"version\": 1, \"subsystems\": [");
  ParadeOptions options = small_options();
  options.recipe = broken;
  Result<std::unique_ptr<Parade>> parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_NE(parade.error().message.find("broken.json"), std::string::npos) << parade.error().message;
  EXPECT_EQ(parade.error().message.find('\n'), std::string::npos);

  // Valid JSON naming a bone the horse does not have: checked against the model.
  std::string text(systems::builtin_recipe_json());
  const std::size_t at = text.find("\"belly\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 7, "\"wing_l\"");
  const std::filesystem::path winged = dir.path() / "winged.json";
  write_file(winged, text);
  options.recipe = winged;
  parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_NE(parade.error().message.find("winged.json"), std::string::npos) << parade.error().message;
  EXPECT_NE(parade.error().message.find("wing_l"), std::string::npos) << parade.error().message;

  options.recipe = dir.path() / "missing.json";
  parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_NE(parade.error().message.find("missing.json"), std::string::npos) << parade.error().message;
}

TEST(Parade, ABadModelIsAnErrorNamingTheFile) {
  render::NullLogger logger;
  TempDir dir("model");
  const std::filesystem::path truncated = dir.path() / "truncated.glb";
  write_file(truncated, "glTF");
  ParadeOptions options = small_options();
  options.model = truncated;
  Result<std::unique_ptr<Parade>> parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_NE(parade.error().message.find("truncated.glb"), std::string::npos) << parade.error().message;
  options.model = dir.path() / "missing.glb";
  parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_NE(parade.error().message.find("missing.glb"), std::string::npos) << parade.error().message;
}

TEST(ParseFrameSize, FramesAreBoundedEachWayAndInAll) {
  EXPECT_TRUE(check_frame_size({8192, 8192}).has_value());
  EXPECT_TRUE(check_frame_size({16384, 16}).has_value());
  for (FrameSize bad : {FrameSize{0, 0}, FrameSize{-5, 10}, FrameSize{16385, 1}}) {
    const Status checked = check_frame_size(bad);
    ASSERT_FALSE(checked.has_value());
    EXPECT_NE(checked.error().message.find("each side must be 1 to 16384"), std::string::npos);
  }
  const Status huge = check_frame_size({16384, 16384});
  ASSERT_FALSE(huge.has_value());
  EXPECT_EQ(huge.error().message, "size 16384x16384: more than the limit of 67108864 pixels (8192x8192)");
}

TEST(ParadeCommand, OutOfRangeSizesAndCrowdsAreBadCommandLines) {
  // They exited 1 (a failure) after loading; a bad command line is 2, before anything runs.
  const std::vector<std::vector<std::string>> lines = {
      {"parade", "--headless", "--frames", "1", "--size", "0x0"},
      {"parade", "--headless", "--frames", "1", "--size", "16384x16384"},
      {"parade", "--headless", "--frames", "1", "--horses", "100000"},
      {"parade", "--headless", "--frames", "1", "--texture-size", "17"},
  };
  for (const auto& line : lines) {
    const auto outcome = cli::test_support::run_herd(line);
    EXPECT_EQ(outcome.status, 2) << line.back() << ": " << outcome.err;
    EXPECT_EQ(outcome.err.find("herd parade: --"), 0u) << outcome.err;
    EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << outcome.err;
  }
}

TEST(Parade, BadSizesAreErrorsBeforeAnythingStarts) {
  render::NullLogger logger;
  ParadeOptions options = small_options();
  options.size = {0, 180};
  Result<std::unique_ptr<Parade>> parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_NE(parade.error().message.find("size 0x180"), std::string::npos) << parade.error().message;
  // A texture budget that holds not one coat of the smallest class.
  options = small_options();
  options.texture_budget = 1000;
  parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_NE(parade.error().message.find("texture budget"), std::string::npos) << parade.error().message;
  options.horses = 0;
  parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_NE(parade.error().message.find("horses"), std::string::npos) << parade.error().message;
  options = small_options();
  options.mask_scale = 3;
  parade = Parade::create(options, logger);
  ASSERT_FALSE(parade.has_value());
  EXPECT_EQ(parade.error().message, "mask scale 3: expected 1, 2 or 4");
}

// Compressed coats (issue 18): the same parade with BC1 or BC7 coats as with RGBA8 ones, frame
// for frame close but not equal (the coats' blocks differ, nothing else), with layers an eighth or
// a quarter as large; recycled horses get coats encoded as their jobs' last steps.
TEST(Parade, CompressedCoatsDrawTheSameParade) {
  render::NullLogger logger;
  ParadeOptions options = small_options(3);
  options.size = {640, 360};
  options.texture_size = 256;
  options.time_scale = 60.0;  // two seconds a frame: horses recycle within the run
  std::vector<anim::Image> rgba8_frames;
  for (render::CoatFormat format :
       {render::CoatFormat::rgba8, render::CoatFormat::bc1, render::CoatFormat::bc7}) {
    SCOPED_TRACE(std::string(render::to_string(format)));
    options.coat_format = format;
    auto parade = make(options, logger);
    ASSERT_TRUE(parade);
    std::vector<anim::Image> frames;
    for (int i = 0; i < 12; ++i) {
      ASSERT_TRUE(parade->step().has_value());
      if (i % 4 == 3) frames.push_back(parade->last_frame());
    }
    EXPECT_GT(parade->counters().recycles, 0u);
    EXPECT_EQ(parade->counters().failed, 0u);
    // Three horses and the base layer in each class (256² down to 32²).
    EXPECT_EQ(parade->stats().texture_array_bytes,
              4u * (render::coat_bytes(256, format) + render::coat_bytes(128, format) +
                    render::coat_bytes(64, format) + render::coat_bytes(32, format)));
    if (format == render::CoatFormat::rgba8) {
      rgba8_frames = std::move(frames);
      continue;
    }
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const std::vector<std::uint8_t>& a = rgba8_frames[f].pixels;
      const std::vector<std::uint8_t>& b = frames[f].pixels;
      ASSERT_EQ(a.size(), b.size());
      double squared = 0.0;
      for (std::size_t i = 0; i < a.size(); ++i) squared += (a[i] - b[i]) * (a[i] - b[i]);
      EXPECT_GT(squared, 0.0) << "frame " << f << ": the coats are the compressed ones";
      const double psnr = 10.0 * std::log10(255.0 * 255.0 * static_cast<double>(a.size()) / squared);
      EXPECT_GE(psnr, 35.0) << "frame " << f;
    }
  }
}

// The texture budget plans the coat classes (issue 18 §2): in 64 MiB two horses get every class
// (1024² to 128², three layers each with the base layer); in 8 MiB no 1024² coat fits, one
// 512² does, and new coats are made at 256², the largest class that holds both.
TEST(Parade, TheTextureBudgetPlansTheCoatClasses) {
  render::NullLogger logger;
  ParadeOptions options = small_options();
  options.texture_size = 0;
  options.horses = 2;
  options.texture_budget = 64ull << 20;
  auto parade = make(options, logger);
  ASSERT_TRUE(parade);
  EXPECT_EQ(parade->options().texture_size, 1024);
  EXPECT_EQ(parade->texture_layers(), 4 * 3);
  std::vector<CoatClassStats> classes = parade->coat_classes();
  ASSERT_EQ(classes.size(), 4u);
  EXPECT_EQ(classes[3].size, 128);
  EXPECT_EQ(classes[3].capacity, 2u);
  EXPECT_EQ(classes[0].layer_bytes, render::coat_bytes(1024, render::CoatFormat::rgba8));
  parade.reset();
  options.texture_budget = 8ull << 20;
  parade = make(options, logger);
  ASSERT_TRUE(parade);
  EXPECT_EQ(parade->options().texture_size, 512);
  classes = parade->coat_classes();
  ASSERT_EQ(classes.size(), 3u);
  EXPECT_EQ(classes[0].capacity, 1u);
  EXPECT_LE(parade->texture_array_bytes(), 8ull << 20);
  ASSERT_TRUE(parade->step().has_value());
  // Both horses show coats, one of them at most in the 512² class.
  std::uint64_t shown = 0;
  for (const CoatClassStats& c : parade->stats().coat_classes) shown += c.coats;
  EXPECT_EQ(shown, 2u);
}

using cli::test_support::Outcome;
using cli::test_support::run_herd;

TEST(ParadeCommand, WritesFramesAndStats) {
  TempDir dir("command");
  const std::filesystem::path out = dir.path() / "run";
  const Outcome result =
      run_herd({"parade", "--headless", "--frames", "3", "--out", out.string(), "--horses", "2", "--size",
                "320x180", "--texture-size", "128", "--seed", "5", "--mask-scale", "2", "--msaa", "4"});
  ASSERT_EQ(result.status, 0) << result.err;
  for (const char* name : {"frame_00000.png", "frame_00001.png", "frame_00002.png", "stats.json"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(out / name)) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(out / "frame_00003.png"));
  std::ifstream in(out / "stats.json");
  const nlohmann::json stats = nlohmann::json::parse(in);
  EXPECT_EQ(stats["frames"], 3);
  for (const char* key : {"median", "p99"}) EXPECT_GT(stats["frame_ms"][key].get<double>(), 0.0) << key;
  EXPECT_GE(stats["variations_generated"].get<int>(), 2);  // two coats, and maybe some made ahead
  EXPECT_EQ(stats["recycles"], 0);
  EXPECT_GT(stats["texture_memory"]["total_bytes"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(stats["options"]["size"], "320x180");
  EXPECT_EQ(stats["options"]["seed"], 5);
  EXPECT_EQ(stats["options"]["mask_scale"], 2);
  EXPECT_EQ(stats["options"]["samples"], 4);
  EXPECT_EQ(stats["options"]["coat_format"], "rgba8");
  EXPECT_EQ(stats["texture_memory"]["coat_format"], "rgba8");
  EXPECT_EQ(stats["texture_memory"]["layer_bytes"], render::coat_bytes(128, render::CoatFormat::rgba8));
  EXPECT_EQ(stats["options"]["lod"], true);
  EXPECT_EQ(stats["options"]["cull"], true);
  // Both horses are drawn or culled, each at one of the built-in horse's five levels.
  const nlohmann::json& last = stats["last_frame"];
  ASSERT_EQ(last["drawn_per_level"].size(), 5u);
  std::size_t drawn = 0;
  for (const auto& n : last["drawn_per_level"]) drawn += n.get<std::size_t>();
  EXPECT_EQ(drawn + last["culled"].get<std::size_t>(), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run.partial"));
}

TEST(ParadeCommand, BadInputWritesNothing) {
  TempDir dir("bad");
  const std::filesystem::path out = dir.path() / "run";
  Outcome result = run_herd({"parade", "--headless", "--frames", "2", "--out", out.string(), "--recipe",
                             (dir.path() / "nope.json").string()});
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err.rfind("herd parade: ", 0), 0u) << result.err;
  EXPECT_NE(result.err.find("nope.json"), std::string::npos) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run.partial"));

  // More samples a pixel than the GPU draws (llvmpipe: 4) is one line naming its limit, and
  // nothing written; a GPU that draws 8 runs.
  result = run_herd({"parade", "--headless", "--frames", "1", "--size", "64x36", "--texture-size", "64",
                     "--horses", "1", "--msaa", "8", "--out", out.string()});
  if (result.status != 0) {
    EXPECT_EQ(result.status, 1);
    EXPECT_NE(result.err.find("8 samples a pixel outside 1.."), std::string::npos) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1);
    EXPECT_FALSE(std::filesystem::exists(out));
  }

  // Usage errors exit 2.
  EXPECT_EQ(run_herd({"parade", "--size", "big"}).status, 2);
  EXPECT_EQ(run_herd({"parade", "--headless", "--window"}).status, 2);
  EXPECT_EQ(run_herd({"parade", "--out", out.string()}).status, 2);
  EXPECT_EQ(run_herd({"parade", "--horses", "0"}).status, 2);
  EXPECT_EQ(run_herd({"parade", "--mask-scale", "8"}).status, 2);
  const Outcome no_budget = run_herd({"parade", "--texture-budget", "0.01", "--out", out.string(), "--frames", "1"});
  EXPECT_EQ(no_budget.status, 2);
  EXPECT_NE(no_budget.err.find("--texture-budget 0.01 MiB (10485 bytes) holds no 128px rgba8 coat"),
            std::string::npos)
      << no_budget.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const Outcome no_format = run_herd({"parade", "--coat-format", "dxt5"});
  EXPECT_EQ(no_format.status, 2);
  EXPECT_NE(no_format.err.find("--coat-format: expected rgba8, bc1 or bc7, got 'dxt5'"), std::string::npos)
      << no_format.err;
  const Outcome no_view = run_herd({"parade", "--view", "top"});
  EXPECT_EQ(no_view.status, 2);
  EXPECT_NE(no_view.err.find("--view: expected side or field, got 'top'"), std::string::npos) << no_view.err;
  for (const char* samples : {"0", "3", "16", "four"}) {
    const Outcome bad = run_herd({"parade", "--msaa", samples});
    EXPECT_EQ(bad.status, 2) << samples;
    EXPECT_NE(bad.err.find(std::string("--msaa: expected 1, 2, 4 or 8, got '") + samples + "'"), std::string::npos)
        << bad.err;
  }
  for (const char* error : {"0", "-1", "abc", "1e9"}) {
    const Outcome bad = run_herd({"parade", "--lod-error", error});
    EXPECT_EQ(bad.status, 2) << error;
    EXPECT_NE(bad.err.find("--lod-error"), std::string::npos) << bad.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ParadeCommand, TheTextureSizeIsAPowerOfTwoFrom16To4096) {
  // The one check of a coat's size before the variator (cli::texture_size), as parade, soak and
  // vary take it: exit 2 and one line, before anything is made.
  const std::vector<std::vector<std::string>> commands = {{"parade", "--headless", "--frames", "1"},
                                                          {"soak", "--seconds", "2"},
                                                          {"vary", "--count", "1", "--out", "unused"}};
  for (const std::vector<std::string>& command : commands) {
    for (const char* size : {"100", "8", "8192", "0", "1k"}) {
      std::vector<std::string> args = command;
      args.insert(args.end(), {"--texture-size", size});
      const Outcome result = run_herd(args);
      EXPECT_EQ(result.status, 2) << command[0] << " " << size;
      EXPECT_EQ(result.err, "herd " + command[0] +
                                ": --texture-size: expected a power of two from 16 to 4096, got '" + size +
                                "' (see 'herd " + command[0] + " --help')\n");
    }
  }
  EXPECT_FALSE(std::filesystem::exists("unused"));
}

// A model herd did not make: four legs, its clip walking in place, centimetres, facing -x, two
// meshes on one skin, and a recipe on its own bones.
std::pair<std::string, std::string> walker_files(const TempDir& dir, bool two_textures = false) {
  const std::filesystem::path model = dir.path() / "walker.glb";
  const Status saved = anim::save_glb(
      herd::testing::walker_model(
          {.unit = 100.0f, .forward = {-1.0f, 0.0f, 0.0f}, .two_meshes = true, .two_textures = two_textures}),
      model);
  EXPECT_TRUE(saved.has_value()) << saved.error().message;
  const std::filesystem::path recipe = dir.path() / "walker.json";
  write_file(recipe, herd::testing::walker_recipe_json);
  return {model.string(), recipe.string()};
}

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A frame's time splits into its parts: each within the part it belongs to, the readback only
// when the frame is read back.
TEST(Parade, FrameTimesSplitIntoTheirParts) {
  render::StderrLogger logger(render::LogLevel::warning);
  ParadeOptions options = small_options(3);
  for (const bool capture : {true, false}) {
    options.capture = capture;
    auto parade = make(options, logger);
    ASSERT_TRUE(parade);
    const Result<FrameTimings> t = parade->step();
    ASSERT_TRUE(t.has_value()) << t.error().message;
    EXPECT_GT(t->palettes_ms, 0.0);
    EXPECT_LE(t->palettes_ms, t->simulation_ms);
    EXPECT_GT(t->submit_ms, 0.0);
    EXPECT_GE(t->select_ms, 0.0);
    EXPECT_GE(t->finish_ms, 0.0);
    EXPECT_LE(t->select_ms + t->submit_ms + t->finish_ms + t->readback_ms, t->render_ms + 1e-6);
    EXPECT_LE(t->simulation_ms + t->variation_ms + t->render_ms, t->total_ms + 1e-6);
    if (capture) {
      EXPECT_GT(t->readback_ms, 0.0);
    } else {
      EXPECT_EQ(t->readback_ms, 0.0);
    }
  }
}

// The field view with pose culling (the default) draws the frames of one that poses every horse
// every frame, while leaving the palettes of the horses out of view uncomputed.
TEST(Parade, PoseCullingChangesNoPixel) {
  render::StderrLogger logger(render::LogLevel::warning);
  ParadeOptions options = small_options(5);
  options.view = View::field;
  options.horses = 200;
  options.texture_size = 16;
  ParadeOptions posing_all = options;
  posing_all.cull_palettes = false;
  auto culled = make(options, logger);
  auto all = make(posing_all, logger);
  ASSERT_TRUE(culled && all);
  for (int frame = 0; frame < 3; ++frame) {
    ASSERT_TRUE(culled->step().has_value());
    ASSERT_TRUE(all->step().has_value());
    EXPECT_EQ(frame_hash(culled->last_frame()), frame_hash(all->last_frame())) << frame;
  }
  EXPECT_GT(culled->stats().unposed, 0u);
  EXPECT_EQ(culled->stats().unposed, culled->stats().culled);
  EXPECT_EQ(all->stats().unposed, 0u);
  EXPECT_EQ(all->stats().culled, culled->stats().culled);
}

TEST(ParadeCommand, AnInPlaceWalkerInCentimetresParades) {
  TempDir dir("walker");
  const auto [model, recipe] = walker_files(dir);
  const std::filesystem::path out = dir.path() / "run";
  const Outcome result =
      run_herd({"parade", "--headless", "--frames", "8", "--out", out.string(), "--size", "160x90",
                "--texture-size", "64", "--horses", "3", "--model", model, "--recipe", recipe});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("walks its clip 'Trot cycle'"), std::string::npos) << result.out;
  // They walk: the first and last frames differ.
  EXPECT_NE(file_bytes(out / "frame_00000.png"), file_bytes(out / "frame_00007.png"));
}

TEST(ParadeCommand, AWalkerWithATextureAMeshVariesBoth) {
  // The legs' own texture shares the coat (pack_coat_atlas): with variations their pixels change
  // from the base coat's, as the body's do.
  TempDir dir("walker_textures");
  const auto [model, recipe] = walker_files(dir, true);
  const auto frame = [&](bool variations) {
    const std::filesystem::path out = dir.path() / (variations ? "varied" : "plain");
    std::vector<std::string> args = {
        "parade",         "--headless", "--frames", "1", "--out",   out.string(), "--size",   "320x180",
        "--texture-size", "64",         "--horses", "3", "--model", model,        "--recipe", recipe};
    if (!variations) args.push_back("--no-variations");
    const Outcome result = run_herd(args);
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_EQ(result.err.find("warning"), std::string::npos) << result.err;
    return anim::decode_image(file_bytes(out / "frame_00000.png"), "frame").value();
  };
  const anim::Image plain = frame(false);
  const anim::Image varied = frame(true);
  // Count the pixels that are blue-grey stockings in the plain frame and changed when varied.
  int legs = 0;
  int changed = 0;
  for (std::size_t i = 0; i + 2 < plain.pixels.size(); i += static_cast<std::size_t>(plain.channels)) {
    if (!(plain.pixels[i + 2] > 120 && plain.pixels[i] < 90)) continue;
    ++legs;
    if (std::abs(static_cast<int>(plain.pixels[i + 2]) - static_cast<int>(varied.pixels[i + 2])) > 20)
      ++changed;
  }
  EXPECT_GT(legs, 50);
  EXPECT_GT(changed, legs / 20) << legs;  // none without the atlas: the legs kept their texture
}

TEST(ParadeCommand, AClipThatIsNotThereListsTheClips) {
  TempDir dir("clip");
  const auto [model, recipe] = walker_files(dir);
  const std::filesystem::path out = dir.path() / "run";
  const Outcome result = run_herd({"parade", "--headless", "--frames", "2", "--out", out.string(), "--model",
                                   model, "--recipe", recipe, "--clip", "Gallop"});
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err,
            "herd parade: " + model + ": animations: no clip 'Gallop' (the clips: 'Trot cycle')\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(run_herd({"parade", "--clip", ""}).status, 2);
}

#ifdef HERD_FOX_MODEL
TEST(ParadeCommand, TheFoxParadesTheSameForTheSameSeed) {
  TempDir dir("fox");
  const auto frames = [&](const char* seed, const char* name) {
    const std::filesystem::path out = dir.path() / name;
    const Outcome result =
        run_herd({"parade", "--headless", "--frames", "2", "--out", out.string(), "--size", "160x90",
                  "--texture-size", "64", "--horses", "3", "--seed", seed, "--model", HERD_FOX_MODEL,
                  "--recipe", HERD_SOURCE_DIR "/systems/recipes/fox.json"});
    EXPECT_EQ(result.status, 0) << result.err;
    EXPECT_NE(result.out.find("walks its clip 'Walk'"), std::string::npos) << result.out;
    return file_bytes(out / "frame_00001.png");
  };
  const std::vector<std::uint8_t> a = frames("4", "a");
  EXPECT_EQ(a, frames("4", "b"));
  EXPECT_NE(a, frames("5", "c"));
}

TEST(ParadeCommand, TheFoxsPawsAreHeldOnTheGroundUnlessAskedNot) {
  TempDir dir("fox_lock");
  const auto walk = [&](bool lock) {
    const std::filesystem::path out = dir.path() / (lock ? "locked" : "as_authored");
    std::vector<std::string> args = {
        "parade",         "--headless",   "--frames", "1",
        "--out",          out.string(),   "--size",   "160x90",
        "--texture-size", "64",           "--horses", "2",
        "--model",        HERD_FOX_MODEL, "--recipe", HERD_SOURCE_DIR "/systems/recipes/fox.json"};
    if (!lock) args.push_back("--no-foot-lock");
    const Outcome result = run_herd(args);
    EXPECT_EQ(result.status, 0) << result.err;
    std::ifstream in(out / "stats.json");
    nlohmann::json stats = nlohmann::json::parse(in);
    stats["printed"] = result.out;
    return stats;
  };
  const nlohmann::json locked = walk(true);
  EXPECT_NE(
      locked["printed"].get<std::string>().find(
          "walks its clip 'Walk', its feet held on the ground: 5.8 cm of sliding as authored, 0.5 cm now\n"),
      std::string::npos)
      << locked["printed"];
  EXPECT_EQ(locked["options"]["foot_lock"], true);
  EXPECT_EQ(locked["walk"]["locked"], true);
  EXPECT_GT(locked["walk"]["sliding_as_authored_m"].get<double>(), 0.04);
  EXPECT_LT(locked["walk"]["sliding_m"].get<double>(), 0.01);
  const nlohmann::json authored = walk(false);
  EXPECT_NE(authored["printed"].get<std::string>().find("walks its clip 'Walk'\n"), std::string::npos)
      << authored["printed"];
  EXPECT_EQ(authored["options"]["foot_lock"], false);
  EXPECT_EQ(authored["walk"]["locked"], false);
  EXPECT_EQ(authored["walk"]["sliding_m"], authored["walk"]["sliding_as_authored_m"]);
  EXPECT_EQ(authored["walk"]["sliding_as_authored_m"], locked["walk"]["sliding_as_authored_m"]);
}

TEST(ParadeCommand, TheHorsesRecipeOnTheFoxNamesTheFoxsNearestBones) {
  const Outcome result = run_herd({"parade", "--headless", "--frames", "1", "--model", HERD_FOX_MODEL});
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("unknown bone 'humerus_fl' (not in skeleton 'Fox'; nearest: b_"),
            std::string::npos)
      << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1);
}
#endif

TEST(ParadeCommand, HelpNamesTheContractFlags) {
  const Outcome result = run_herd({"parade", "--help"});
  EXPECT_EQ(result.status, 0);
  for (const char* flag : {"--headless", "--window", "--horses", "--seed", "--frames", "--out", "--model",
                           "--recipe", "--size", "--mask-scale", "--clip", "--no-foot-lock", "--view",
                           "--lod-error", "--no-lod", "--no-cull", "--coat-format", "--msaa"}) {
    EXPECT_NE(result.out.find(flag), std::string::npos) << flag;
  }
}

}  // namespace
}  // namespace herd::scenes
