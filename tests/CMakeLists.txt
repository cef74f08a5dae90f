find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module; each test file is one concept (see docs/testing.md).
# L1ANDI_TEST_DATA_DIR: this folder (reference data under */data/); L1ANDI_CLI_PATH: the program.
function(l1andi_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json Eigen3::Eigen)
  l1andi_pch(${name} <gtest/gtest.h> <nlohmann/json.hpp> <Eigen/Core>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    L1ANDI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    L1ANDI_CLI_PATH="$<TARGET_FILE:l1andi>"
    L1ANDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE ${L1ANDI_JSON_WARNING_FIXES})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

l1andi_add_test(core_tests
  core/sincos_test.cpp
  core/atan2_test.cpp
  core/round_test.cpp
  core/sha256_test.cpp
  core/folder_lock_test.cpp
  core/inert_text_test.cpp
  core/output_file_test.cpp)
target_link_libraries(core_tests PRIVATE l1andi_core)

l1andi_add_test(lti_tests
  lti/state_space_test.cpp
  lti/lyapunov_test.cpp
  lti/hinf_hankel_test.cpp
  lti/l1_norm_closed_form_test.cpp
  lti/l1_norm_reference_test.cpp
  lti/l1_norm_properties_test.cpp)
target_link_libraries(lti_tests PRIVATE l1andi_lti nlohmann_json::nlohmann_json)

l1andi_add_test(analysis_tests
  analysis/l1_design_test.cpp
  analysis/bound35_test.cpp
  analysis/bounds_reference_test.cpp)
target_link_libraries(analysis_tests PRIVATE l1andi_analysis nlohmann_json::nlohmann_json)

l1andi_add_test(airframe_tests
  airframe/atmosphere_test.cpp
  airframe/rcam_test.cpp
  airframe/rigid_body_test.cpp
  airframe/actuators_test.cpp
  airframe/trim_test.cpp
  airframe/linearise_test.cpp)
target_link_libraries(airframe_tests PRIVATE l1andi_airframe)

l1andi_add_test(control_tests
  control/projection_test.cpp
  control/rate_controller_test.cpp
  control/outer_loop_test.cpp)
target_link_libraries(control_tests PRIVATE l1andi_control)

l1andi_add_test(sim_tests
  sim/closed_loop_test.cpp
  sim/commands_test.cpp
  sim/metrics_test.cpp
  sim/oscillation_test.cpp)
target_link_libraries(sim_tests PRIVATE l1andi_sim)

l1andi_add_test(design_tests
  design/json_input_test.cpp
  design/design_file_test.cpp
  design/design_checks_test.cpp
  design/typed_design_test.cpp)
target_link_libraries(design_tests PRIVATE l1andi_design)

# Runs the built program as a user would; needs the l1andi target built first.
l1andi_add_test(cli_tests
  cli/cli_test.cpp
  cli/trim_cli_test.cpp
  cli/simulate_cli_test.cpp
  cli/campaign_cli_test.cpp
  cli/campaign_faults_test.cpp
  cli/run_cli_test.cpp
  cli/design_checks_cli_test.cpp
  cli/numerical_outcomes_test.cpp)
add_dependencies(cli_tests l1andi)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
# The MPI launcher, when it is built and mpiexec is there (see L1ANDI_MPI).
if(L1ANDI_MPI_ACTIVE AND MPIEXEC_EXECUTABLE)
  target_sources(cli_tests PRIVATE cli/campaign_mpi_test.cpp)
  target_compile_definitions(cli_tests PRIVATE L1ANDI_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

l1andi_add_test(tune_tests
  tune/optimiser_test.cpp
  tune/l1_tuning_test.cpp
  tune/shipped_design_test.cpp
  tune/closed_loop_tuning_test.cpp)
target_link_libraries(tune_tests PRIVATE l1andi_tune l1andi_design l1andi_app l1andi_report)

# The paper's claims on the shipped design (every scenario x controller, about 3 s).
l1andi_add_test(app_tests
  app/scenario_claims_test.cpp
  app/bound35_sites_test.cpp
  app/tuning_problem_test.cpp)
target_link_libraries(app_tests PRIVATE l1andi_app l1andi_job)

l1andi_add_test(tune_cli_tests
  tune/tune_cli_test.cpp)
add_dependencies(tune_cli_tests l1andi)
target_link_libraries(tune_cli_tests PRIVATE nlohmann_json::nlohmann_json)

# Monte Carlo campaigns: statistics, the sampler and the runner's determinism contract.
l1andi_add_test(campaign_tests
  campaign/statistics_test.cpp
  campaign/campaign_test.cpp
  campaign/results_test.cpp
  campaign/metric_table_test.cpp
  campaign/ziggurat_test.cpp)
target_link_libraries(campaign_tests PRIVATE l1andi_campaign l1andi_report)

# The main job: report.json against docs/report.schema.json, a self-contained report.html.
l1andi_add_test(job_tests
  job/main_job_test.cpp
  job/paper_claims_test.cpp
  job/bound_assumptions_test.cpp)
target_link_libraries(job_tests PRIVATE l1andi_job valijson)
target_compile_options(job_tests PRIVATE -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow)

# Hardening (docs/testing.md): hostile inputs, fuzz regressions, property tests over random inputs,
# the CLI on mutated files, escaping and the NaN policy of the report, every output file under
# SIGKILL at random points; faults of the environment and of usage (stdout that cannot be written,
# a size limit, output paths that are no regular file or the input, modes, the run folder, system
# error messages, terminal and report text) and SIGINT/SIGTERM at random points; every numeric
# design key at its schema bounds and beyond (extreme_values_test: an outcome or a message, never
# a crash).
l1andi_add_test(hardening_tests
  hardening/hostile_input_test.cpp
  hardening/random_property_test.cpp
  hardening/cli_hardening_test.cpp
  hardening/report_escaping_test.cpp
  hardening/kill_test.cpp
  hardening/environment_test.cpp
  hardening/interrupt_test.cpp
  hardening/extreme_values_test.cpp)
add_dependencies(hardening_tests l1andi)
target_link_libraries(hardening_tests PRIVATE l1andi_design l1andi_campaign_log l1andi_report
                      l1andi_app l1andi_job)

# The layers of docs/architecture.md, read off the include graph of include/ and src/.
l1andi_add_test(layering_tests layering/layering_test.cpp)
target_link_libraries(layering_tests PRIVATE l1andi_core)

# The regression gate (docs/regression-gate.md): the program's trims, every scenario's runs and a
# 20-run campaign of the shipped designs against tests/regression/expected/ (rewritten by
# tests/regression/update.sh). The toolchain string (with glibc and its libm code paths, added at
# run time) says where the program's arithmetic is the generator's bit for bit (ill-conditioned
# values are compared only there).
l1andi_add_test(regression_tests
  regression/regression_test.cpp)
add_dependencies(regression_tests l1andi)
target_link_libraries(regression_tests PRIVATE nlohmann_json::nlohmann_json)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _l1andi_build_type)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_l1andi_build_type}}" _l1andi_flags)
target_compile_definitions(regression_tests PRIVATE L1ANDI_REGRESSION_TOOLCHAIN="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_SYSTEM_PROCESSOR}, ${CMAKE_BUILD_TYPE} [${_l1andi_flags}], sanitize ${L1ANDI_SANITIZE}, fuzz ${L1ANDI_FUZZ}, LTO ${L1ANDI_LTO_ACTIVE}, Eigen ${Eigen3_VERSION}")
