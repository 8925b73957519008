add_executable(dive_bench bench_closed_loop.cpp)
target_link_libraries(dive_bench PRIVATE dive_core benchmark::benchmark)
