find_package(benchmark REQUIRED)
add_executable(l1andi_bench l1_norm_bench.cpp)
target_link_libraries(l1andi_bench PRIVATE l1andi_analysis benchmark::benchmark)
