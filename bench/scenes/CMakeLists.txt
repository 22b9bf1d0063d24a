# The parade's benchmarks: headless frame time (median, p99) for 9, 100 and 1,000 horses and the
# frame time spread while horses recycle. The runner lives in the herd executable's library.
# BM_FieldFloor: the rasteriser's own cost for the field view's triangles, drawn with the least
# shader work (field_floor_bench.cpp).
herd_benchmark(herd_scenes_bench SOURCES parade_bench.cpp field_floor_bench.cpp LIBS herd_cli PkgConfig::epoxy)
