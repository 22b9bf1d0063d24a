# herd::systems benchmarks: the simulation's per-frame cost without rendering.
herd_benchmark(herd_systems_bench SOURCES simulation_bench.cpp LIBS herd::systems)
# Coats of the parade recipe through the TextureVariator, whole and as VariationJob steps, and
# their block compression beside libsquish's (a benchmark-only dependency: the anchor herd's
# encoder is measured against). Found by file, not pkg-config: Debian's libsquish.pc has an
# empty prefix, so its include path is "/include", which CMake refuses on an imported target.
find_path(HERD_SQUISH_INCLUDE_DIR squish.h REQUIRED)
find_library(HERD_SQUISH_LIBRARY squish REQUIRED)
herd_benchmark(herd_coat_bench SOURCES coat_bench.cpp LIBS herd::systems herd::render ${HERD_SQUISH_LIBRARY})
target_include_directories(herd_coat_bench PRIVATE ${HERD_SQUISH_INCLUDE_DIR})
