# herd::systems benchmarks: the simulation's per-frame cost without rendering.
herd_benchmark(herd_systems_bench SOURCES simulation_bench.cpp LIBS herd::systems)
