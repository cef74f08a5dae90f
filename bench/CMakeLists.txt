find_package(benchmark REQUIRED)
add_executable(l1andi_bench l1_norm_bench.cpp)
target_link_libraries(l1andi_bench PRIVATE l1andi_analysis benchmark::benchmark
                      nlohmann_json::nlohmann_json)
target_compile_definitions(l1andi_bench PRIVATE L1ANDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(l1andi_bench PRIVATE ${L1ANDI_JSON_WARNING_FIXES})

add_executable(l1andi_airframe_bench airframe_bench.cpp)
target_link_libraries(l1andi_airframe_bench PRIVATE l1andi_airframe benchmark::benchmark)

add_executable(l1andi_sim_bench sim_bench.cpp)
target_link_libraries(l1andi_sim_bench PRIVATE l1andi_sim benchmark::benchmark)
l1andi_lto_link(l1andi_sim_bench)  # as the program (see L1ANDI_LTO)

add_executable(l1andi_tune_bench tune_bench.cpp)
target_link_libraries(l1andi_tune_bench PRIVATE l1andi_design l1andi_app benchmark::benchmark)
target_compile_definitions(l1andi_tune_bench PRIVATE L1ANDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(l1andi_tune_bench PRIVATE ${L1ANDI_JSON_WARNING_FIXES})

add_executable(l1andi_campaign_bench campaign_bench.cpp)
target_link_libraries(l1andi_campaign_bench PRIVATE l1andi_report benchmark::benchmark)
target_compile_definitions(l1andi_campaign_bench PRIVATE L1ANDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
l1andi_lto_link(l1andi_campaign_bench)
target_compile_options(l1andi_campaign_bench PRIVATE ${L1ANDI_JSON_WARNING_FIXES})
