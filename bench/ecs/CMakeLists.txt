herd_benchmark(herd_ecs_bench SOURCES ecs_bench.cpp LIBS herd::ecs)
