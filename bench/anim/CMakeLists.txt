# herd::anim benchmarks: the herd's per-frame animation cost.
herd_benchmark(herd_anim_bench SOURCES crowd_bench.cpp LIBS herd::anim)
