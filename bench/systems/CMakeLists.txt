# herd::systems benchmarks: the simulation's per-frame cost without rendering.
herd_benchmark(herd_systems_bench SOURCES simulation_bench.cpp LIBS herd::systems)
# Coats of the parade recipe through the TextureVariator, whole and as VariationJob steps, and
# their block compression beside libsquish's (a benchmark-only dependency: the anchor herd's
# encoder is measured against).
find_package(PkgConfig REQUIRED)
pkg_check_modules(squish REQUIRED IMPORTED_TARGET libsquish)
herd_benchmark(herd_coat_bench SOURCES coat_bench.cpp LIBS herd::systems herd::render PkgConfig::squish)
