# Texture-variation benchmarks: ms per variation at 512², 1024², 2048² and per pass.
herd_benchmark(herd_render_bench SOURCES render_bench.cpp LIBS herd::render)
