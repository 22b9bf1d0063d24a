#include "soak.hpp"
#include "process_memory.hpp"
#include "soak_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace herd::scenes {
namespace {

constexpr std::uint64_t mb = 1'000'000;

// A steady run: `count` samples 0.1 s apart, every figure flat, the pool hitting every acquire
// after the first `misses`.
SoakRun flat_run(bool variations, std::size_t count = 100, std::uint64_t misses = 4) {
  SoakRun run;
  run.name = variations ? "variations_on" : "variations_off";
  run.variations = variations;
  for (std::size_t i = 0; i < count; ++i) {
    SoakSample s;
    s.seconds = 0.1 * static_cast<double>(i);
    s.frame = 3 * i;
    s.gl_textures = s.gl_framebuffers = variations ? 12 : 1;
    s.assigned_bytes = 6 * mb;
    s.idle_bytes = variations ? 20 * mb : 0;
    s.free_stack_bytes = variations ? 10 * mb : 0;
    s.fixed_gpu_bytes = 56 * mb;
    s.rss_bytes = (variations ? 400 : 300) * mb;
    s.pool_misses = variations ? misses : 0;
    s.pool_hits = variations ? 10 * i : 0;
    s.recycles = i / 2;
    s.variations = variations ? i / 2 : 0;
    run.samples.push_back(s);
  }
  return run;
}

TEST(Soak, LeastSquaresSlopeOfALine) {
  const std::vector<double> x = {0, 1, 2, 3, 4};
  const std::vector<double> y = {1, 3, 5, 7, 9};
  EXPECT_DOUBLE_EQ(least_squares_slope(x, y), 2.0);
  EXPECT_DOUBLE_EQ(least_squares_slope(std::vector<double>{1.0}, std::vector<double>{5.0}), 0.0);
  EXPECT_DOUBLE_EQ(least_squares_slope(std::vector<double>{2, 2, 2}, std::vector<double>{1, 2, 3}), 0.0);
  // A sawtooth has the small slope of its phase (it ends high), not zero.
  const std::vector<double> saw_x = {0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> saw_y = {0, 1, 0, 1, 0, 1, 0, 1};
  EXPECT_DOUBLE_EQ(least_squares_slope(saw_x, saw_y), 2.0 / 42.0);  // Sxy = 2, Sxx = 42
}

TEST(Soak, FlatRunsPass) {
  const std::vector<SoakRun> runs = {flat_run(false), flat_run(true)};
  const SoakSummary summary = summarise(runs, 9, 5.6e6);
  ASSERT_EQ(summary.runs.size(), 2u);
  for (const RunSummary& run : summary.runs) {
    EXPECT_TRUE(run.rss_ok) << run.name;
    EXPECT_TRUE(run.tracked_ok) << run.name;
    EXPECT_TRUE(run.objects_ok) << run.name;
    EXPECT_TRUE(run.hit_rate_ok) << run.name;
    EXPECT_DOUBLE_EQ(run.rss.drift_per_second, 0.0);
    EXPECT_DOUBLE_EQ(run.rss.steady_deviation, 0.0);
  }
  EXPECT_TRUE(summary.pass());
  const RunSummary& on = summary.runs[1];
  EXPECT_DOUBLE_EQ(on.rss.peak, 400.0 * mb);
  EXPECT_DOUBLE_EQ(on.rss.mean, 400.0 * mb);
  EXPECT_DOUBLE_EQ(on.tracked_gpu.mean, 92.0 * mb);
  EXPECT_NEAR(on.seconds, 9.9, 1e-9);
  EXPECT_EQ(on.recycles, 49u);
  EXPECT_NEAR(on.variations_per_second, 49.0 / 9.9, 1e-9);
  ASSERT_TRUE(on.steady_hit_rate);
  EXPECT_DOUBLE_EQ(*on.steady_hit_rate, 1.0);  // the misses were all before the warm-up ended
  ASSERT_TRUE(on.hit_rate);
  EXPECT_DOUBLE_EQ(*on.hit_rate, 990.0 / 994.0);
  // Variations off acquires nothing: no hit rate, and nothing to fail.
  EXPECT_FALSE(summary.runs[0].steady_hit_rate);
  EXPECT_FALSE(summary.runs[0].hit_rate);
  // Per horse: (400 − 300) MB of RSS and (92 − 62) MB of tracked bytes over 9 horses.
  EXPECT_NEAR(summary.per_horse.rss_bytes, 100.0 * mb / 9.0, 1.0);
  EXPECT_NEAR(summary.per_horse.tracked_gpu_bytes, 30.0 * mb / 9.0, 1.0);
  EXPECT_DOUBLE_EQ(summary.per_horse.layer_bytes, 5.6e6);
  const std::string line = summary.verdict_line();
  EXPECT_EQ(line.rfind("herd soak: PASS off: rss 300.0 MB", 0), 0u) << line;
  EXPECT_NE(line.find("| on: rss 400.0 MB"), std::string::npos) << line;
  EXPECT_NE(line.find("hits 100.00% of"), std::string::npos) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos);
}

TEST(Soak, AHostLeakFails) {
  SoakRun run = flat_run(true);
  // 1 MB per second on 400 MB: about ±1.1 % around the steady mean, within the tolerance...
  for (SoakSample& s : run.samples) s.rss_bytes += static_cast<std::uint64_t>(s.seconds * 1.0 * mb);
  RunSummary small = summarise_run(run);
  EXPECT_TRUE(small.rss_ok);
  EXPECT_NEAR(small.rss.drift_per_second, 1.0 * mb, 1e3);
  // ... 4 MB per second is about ±4.2 %: a leak.
  for (SoakSample& s : run.samples) s.rss_bytes += static_cast<std::uint64_t>(s.seconds * 3.0 * mb);
  const RunSummary leak = summarise_run(run);
  EXPECT_FALSE(leak.rss_ok);
  EXPECT_TRUE(leak.tracked_ok);
  EXPECT_FALSE(leak.pass());
  EXPECT_NEAR(leak.rss.drift_per_second, 4.0 * mb, 1e3);
  const std::vector<SoakRun> runs = {flat_run(false), run};
  const SoakSummary summary = summarise(runs, 9, 5.6e6);
  EXPECT_FALSE(summary.pass());
  EXPECT_EQ(summary.verdict_line().rfind("herd soak: FAIL", 0), 0u);
  EXPECT_NE(summary.verdict_line().find("drift +240.00 MB/min FAIL"), std::string::npos)
      << summary.verdict_line();
}

TEST(Soak, AGpuLeakFailsOnBytesAndObjects) {
  SoakRun run = flat_run(true);
  // One more 5.6 MB target every second that never goes back.
  for (SoakSample& s : run.samples) {
    const auto leaked = static_cast<std::uint64_t>(s.seconds);
    s.assigned_bytes += leaked * 5'600'000;
    s.gl_textures += leaked;
    s.gl_framebuffers += leaked;
  }
  const RunSummary summary = summarise_run(run);
  EXPECT_TRUE(summary.rss_ok);
  EXPECT_FALSE(summary.tracked_ok);
  EXPECT_FALSE(summary.objects_ok);  // 12 → 21 textures: more than the free stack's 7
  EXPECT_GT(summary.tracked_gpu.drift_per_second, 4.0 * mb);
}

TEST(Soak, ObjectCountsMayMoveWithinThePoolsBound) {
  SoakRun run = flat_run(true);
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    run.samples[i].gl_textures = run.samples[i].gl_framebuffers = 12 + (i % 8);  // 12..19: a band of 7
  }
  EXPECT_TRUE(summarise_run(run).objects_ok);
  run.samples.back().gl_textures = 20;
  EXPECT_FALSE(summarise_run(run).objects_ok);
}

TEST(Soak, TheWarmUpIsNotJudged) {
  SoakRun run = flat_run(true);
  // RSS climbing during the first 10 % and flat after it.
  for (SoakSample& s : run.samples) {
    if (s.seconds < 0.99) s.rss_bytes = static_cast<std::uint64_t>(100.0 * mb + s.seconds * 300.0 * mb);
  }
  const RunSummary summary = summarise_run(run);
  EXPECT_TRUE(summary.rss_ok);
  EXPECT_DOUBLE_EQ(summary.rss.steady_mean, 400.0 * mb);
  EXPECT_LT(summary.rss.mean, 400.0 * mb);
  EXPECT_DOUBLE_EQ(summary.rss.minimum, 100.0 * mb);
}

TEST(Soak, ALowHitRateFails) {
  SoakRun run = flat_run(true);
  // After the warm-up, one miss for every 9 hits: 90 %.
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    run.samples[i].pool_hits = 9 * i;
    run.samples[i].pool_misses = i;
  }
  const RunSummary low = summarise_run(run);
  ASSERT_TRUE(low.steady_hit_rate);
  EXPECT_NEAR(*low.steady_hit_rate, 0.9, 1e-9);
  EXPECT_FALSE(low.hit_rate_ok);
  EXPECT_FALSE(low.pass());
  // 96 % passes.
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    run.samples[i].pool_hits = 24 * i;
    run.samples[i].pool_misses = i;
  }
  const RunSummary high = summarise_run(run);
  EXPECT_NEAR(*high.steady_hit_rate, 0.96, 1e-9);
  EXPECT_TRUE(high.hit_rate_ok);
}

TEST(Soak, NoSamplesIsNoPass) {
  SoakRun run;
  run.name = "variations_on";
  run.variations = true;
  EXPECT_FALSE(summarise_run(run).pass());
  EXPECT_FALSE(summarise(std::vector<SoakRun>{}, 9, 0.0).pass());
}

TEST(Soak, ZeroMeanAllowsOnlyZeros) {
  SoakRun run = flat_run(false);
  for (SoakSample& s : run.samples) s.fixed_gpu_bytes = 0;
  for (SoakSample& s : run.samples) s.assigned_bytes = 0;
  EXPECT_TRUE(summarise_run(run).tracked_ok);
  run.samples.back().assigned_bytes = 1;
  EXPECT_FALSE(summarise_run(run).tracked_ok);
}

TEST(Soak, DriftIsTheSlopeOverTheSecondHalf) {
  SoakRun run = flat_run(true);
  // Flat for the first half, then rising 2 MB/s.
  for (SoakSample& s : run.samples) {
    if (s.seconds >= 4.95) s.rss_bytes += static_cast<std::uint64_t>((s.seconds - 4.95) * 2.0 * mb);
  }
  EXPECT_NEAR(summarise_run(run).rss.drift_per_second, 2.0 * mb, 0.05 * mb);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

TEST(Soak, CsvHasAColumnPerFigureAndEmptyDriverCells) {
  SoakRun off = flat_run(false, 3);
  SoakRun on = flat_run(true, 2);
  on.samples[1].driver_free_bytes = 70'000 * mb;
  on.samples[1].driver_total_bytes = 80'000 * mb;
  const std::vector<SoakRun> runs = {off, on};
  const std::string csv = soak_csv(runs);
  const std::vector<std::string> lines = split(csv, '\n');
  ASSERT_EQ(lines.size(), 1u + 3u + 2u + 1u);  // header, samples, the empty string after the last '\n'
  EXPECT_TRUE(lines.back().empty());
  const std::vector<std::string> header = split(lines[0], ',');
  const auto columns = soak_csv_columns();
  ASSERT_EQ(header.size(), columns.size());
  for (std::size_t i = 0; i < columns.size(); ++i) EXPECT_EQ(header[i], columns[i]);
  EXPECT_EQ(lines[0],
            "run,seconds,frame,gl_textures,gl_framebuffers,assigned_bytes,intermediate_bytes,idle_bytes,"
            "free_stack_bytes,fixed_gpu_bytes,tracked_gpu_bytes,pool_hits,pool_misses,rss_bytes,"
            "driver_free_bytes,driver_total_bytes,heap_in_use_bytes,heap_free_bytes,heap_mmapped_bytes,"
            "recycles,variations,filter_programs");
  for (std::size_t i = 1; i + 1 < lines.size(); ++i)
    EXPECT_EQ(split(lines[i], ',').size(), columns.size()) << lines[i];
  EXPECT_EQ(lines[5],
            "variations_on,0.100,3,12,12,6000000,0,20000000,10000000,56000000,92000000,10,4,400000000,"
            "70000000000,80000000000,,,,0,0,0");
  // No driver figure: both cells empty; no heap figures: three empty cells.
  EXPECT_EQ(lines[4].substr(lines[4].size() - 12), "0,,,,,,0,0,0");
  SoakRun heap = flat_run(true, 1);
  heap.samples[0].heap_in_use_bytes = 7;
  heap.samples[0].heap_free_bytes = 8;
  heap.samples[0].heap_mmapped_bytes = 9;
  const std::vector<SoakRun> with_heap = {heap};
  EXPECT_EQ(split(soak_csv(with_heap), '\n')[1].substr(0, 14), "variations_on,");
  const std::string line = split(soak_csv(with_heap), '\n')[1];
  EXPECT_EQ(line.substr(line.size() - 12), ",7,8,9,0,0,0");
}

TEST(Soak, JsonCarriesBothRunsAndTheVerdict) {
  const std::vector<SoakRun> runs = {flat_run(false), flat_run(true)};
  const SoakSummary summary = summarise(runs, 9, 5.6e6);
  const nlohmann::json json = soak_json(summary, {{"horses", 9}});
  EXPECT_EQ(json["settings"]["horses"], 9);
  EXPECT_TRUE(json["pass"].get<bool>());
  EXPECT_EQ(json["verdict"], summary.verdict_line());
  EXPECT_DOUBLE_EQ(json["runs"]["variations_on"]["memory"]["rss_bytes"]["peak"].get<double>(), 400.0 * mb);
  EXPECT_TRUE(json["runs"]["variations_off"]["pool"]["steady_hit_rate"].is_null());
  EXPECT_DOUBLE_EQ(json["runs"]["variations_on"]["pool"]["steady_hit_rate"].get<double>(), 1.0);
  EXPECT_TRUE(json["runs"]["variations_on"]["memory"]["driver_used_bytes"].is_null());
  EXPECT_NEAR(json["memory_per_horse"]["rss_bytes"].get<double>(), 100.0 * mb / 9.0, 1.0);
  EXPECT_EQ(json["runs"]["variations_on"]["recycles"], 49);
}

TEST(Soak, JsonListsThePoolsCountersPerKey) {
  std::vector<SoakRun> runs = {flat_run(false), flat_run(true)};
  runs[1].keys = {{"1024x1024 rgba8 mipmapped", 5'592'404, 90, 1, 9, 1},
                  {"1024x1024 rgba8", 4'194'304, 104, 0, 19, 0}};
  const SoakSummary summary = summarise(runs, 9, 5.6e6);
  ASSERT_EQ(summary.runs[1].keys.size(), 2u);
  const nlohmann::json json = soak_json(summary, {});
  const nlohmann::json& keys = json["runs"]["variations_on"]["pool"]["keys"];
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0]["key"], "1024x1024 rgba8 mipmapped");
  EXPECT_EQ(keys[0]["target_bytes"], 5'592'404);
  EXPECT_EQ(keys[0]["hits"], 90);
  EXPECT_EQ(keys[0]["misses"], 1);
  EXPECT_EQ(keys[0]["expired"], 9);
  EXPECT_EQ(keys[0]["evicted"], 1);
  EXPECT_EQ(keys[1]["key"], "1024x1024 rgba8");
  EXPECT_TRUE(json["runs"]["variations_off"]["pool"]["keys"].empty());
}

// glibc's allocator in use (AddressSanitizer brings its own): the same test as soak.cpp's.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
constexpr bool glibc_malloc = true;
#else
constexpr bool glibc_malloc = false;
#endif

TEST(Soak, HeapFiguresFollowAllocations) {
  if constexpr (glibc_malloc) {
    const std::optional<HeapFigures> before = heap_figures();
    ASSERT_TRUE(before.has_value());
    std::vector<char*> blocks;
    for (int i = 0; i < 64; ++i) blocks.push_back(new char[1000]);  // small: from the heap itself
    const std::optional<HeapFigures> after = heap_figures();
    ASSERT_TRUE(after.has_value());
    EXPECT_GE(after->in_use_bytes, before->in_use_bytes + 60'000);
    for (char* block : blocks) delete[] block;
  } else {
    EXPECT_FALSE(heap_figures().has_value());
  }
}

TEST(Soak, TunedAllocatorMapsLargeBlocksOnTheirOwn) {
  const AllocatorSettings settings = tune_allocator();
  if constexpr (glibc_malloc) {
    ASSERT_TRUE(settings.tuned);
    EXPECT_EQ(settings.mmap_threshold, 256u * 1024u);
    EXPECT_EQ(settings.trim_threshold, 64u * 1024u * 1024u);
    // A block past the threshold that the heap has no free room for (8 MB here) gets its own
    // mapping, given back when freed.
    const std::uint64_t mapped = heap_figures()->mmapped_bytes;
    std::vector<char> block(8u << 20, 1);
    EXPECT_GE(heap_figures()->mmapped_bytes, mapped + (8u << 20));
    block = {};
    block.shrink_to_fit();
    EXPECT_LT(heap_figures()->mmapped_bytes, mapped + (1u << 20));
  } else {
    EXPECT_FALSE(settings.tuned);
  }
}

// Free chunks inside the heap (here 32 MB of 100 KB blocks, under the tuned trim threshold and
// held in place by a block after them) stay resident until release_free_heap() gives their pages back.
TEST(Soak, ReleasingTheFreeHeapGivesItsPagesBack) {
  const AllocatorSettings settings = tune_allocator();
  if constexpr (glibc_malloc) {
    EXPECT_EQ(settings.release_interval, 10.0);
    std::vector<char*> blocks;
    for (int i = 0; i < 320; ++i) {
      blocks.push_back(new char[100'000]);
      std::fill_n(blocks.back(), 100'000, static_cast<char>(i));
    }
    char* const pin = new char[1000];  // the heap's top stays in use: no ordinary trim
    for (char* block : blocks) delete[] block;
    const std::uint64_t kept = resident_set_bytes();
    release_free_heap();
    EXPECT_LT(resident_set_bytes() + (24u << 20), kept);
    delete[] pin;
  } else {
    release_free_heap();  // nothing to do, and nothing goes wrong
    EXPECT_EQ(settings.release_interval, 0.0);
  }
}

TEST(Soak, ResidentSetIsReadAndGrowsWithTouchedMemory) {
  const std::uint64_t before = resident_set_bytes();
  EXPECT_GT(before, 1u << 20);
  std::vector<char> block(64u << 20, 1);
  const std::uint64_t after = resident_set_bytes();
  EXPECT_GT(after, before + (48u << 20));
  EXPECT_EQ(block[12345], 1);
}

}  // namespace
}  // namespace herd::scenes
