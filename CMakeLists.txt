# l1andi — L1-adaptive nonlinear dynamic inversion toolkit.
cmake_minimum_required(VERSION 3.25)
project(l1andi VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Design, tuning and verification of L1-ANDI flight controllers")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(L1ANDI_BUILD_TESTS "Build the GoogleTest suite" ON)
option(L1ANDI_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Hardening (docs/testing.md, docs/errors.md). scripts/test turns them on in CI.
option(L1ANDI_WERROR "Treat warnings in the project's own code as errors" OFF)
option(L1ANDI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(L1ANDI_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; implies sanitizers)" OFF)

# Bitwise-reproducible floating point: no FMA contraction, no -march=native.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
if(L1ANDI_WERROR)
  add_compile_options(-Werror)
endif()
if(L1ANDI_SANITIZE)
  # Every error stops the program (no recovery), so ctest sees a failure; frame pointers give
  # usable stack traces. Run with ASAN_OPTIONS=halt_on_error=1, UBSAN_OPTIONS=halt_on_error=1.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(L1ANDI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "L1ANDI_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # The libraries are instrumented for coverage; only the fuzz executables link libFuzzer's main.
  # -Wno-unknown-warning-option: the GCC-only -Wno-… flags of the JSON targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1 -Wno-unknown-warning-option)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- Dependencies (all Debian 12 packages; see docs/architecture.md "Dependencies") ------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)                     # Boost.Math (header-only)
find_package(NLopt REQUIRED)                          # used by the tuner
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # Ipopt 3.11 has no CMake package
find_package(Threads REQUIRED)

# nlohmann: type errors carry the JSON pointer of the offending value.
add_compile_definitions(JSON_DIAGNOSTICS=1)

configure_file(include/l1andi/core/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/l1andi/core/version.hpp @ONLY)

# Link-time optimisation of the closed loop's hot path (docs/performance.md). The libraries in
# l1andi_lto_objects() are compiled to fat LTO objects (GCC's intermediate code and machine code
# in one object); the program and the simulation/campaign benchmarks link them with -flto, so
# the plant's stage (atmosphere, forces, rigid body, actuators) and the controller inline across
# source files; everything else (the tests) links their machine code as before. No -ffast-math
# and -ffp-contract=off: the same IEEE operations, so the results are bit for bit those of the
# non-LTO build (checked on every scenario's CSVs and a campaign's runs.jsonl). GCC Release
# builds only (the sanitizer and fuzz builds are unchanged).
option(L1ANDI_LTO "Link the program and benchmarks with link-time optimisation (GCC Release)" ON)
set(L1ANDI_LTO_ACTIVE OFF)
if(L1ANDI_LTO AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_BUILD_TYPE STREQUAL "Release"
   AND NOT L1ANDI_SANITIZE AND NOT L1ANDI_FUZZ)
  set(L1ANDI_LTO_ACTIVE ON)
  # Archives of LTO objects need the plugin-aware archiver for their symbol index.
  find_program(L1ANDI_GCC_AR NAMES gcc-ar REQUIRED)
  find_program(L1ANDI_GCC_RANLIB NAMES gcc-ranlib REQUIRED)
  set(CMAKE_AR ${L1ANDI_GCC_AR})
  set(CMAKE_CXX_COMPILER_AR ${L1ANDI_GCC_AR})
  set(CMAKE_RANLIB ${L1ANDI_GCC_RANLIB})
  set(CMAKE_CXX_COMPILER_RANLIB ${L1ANDI_GCC_RANLIB})
endif()
function(l1andi_lto_objects)
  if(L1ANDI_LTO_ACTIVE)
    foreach(t IN LISTS ARGN)
      target_compile_options(${t} PRIVATE -flto=auto -ffat-lto-objects)
    endforeach()
  endif()
endfunction()
function(l1andi_lto_link)
  if(L1ANDI_LTO_ACTIVE)
    foreach(t IN LISTS ARGN)
      target_link_options(${t} PRIVATE -flto=auto)
    endforeach()
  endif()
endfunction()

# Precompiled headers: nlohmann/json (about 25k lines) and Eigen are parsed once per target
# instead of once per source file in the targets that read or write JSON and in the tests
# (gtest too). Only the build time changes; the object code is the same.
option(L1ANDI_PCH "Precompile nlohmann/json, Eigen (and gtest in the tests) per target" ON)
function(l1andi_pch target)
  if(L1ANDI_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# ---- Libraries ----------------------------------------------------------------------------
# One static library per module; lower layers never link higher ones (see docs/architecture.md).
add_library(l1andi_core
  src/core/error.cpp
  src/core/sincos.cpp
  src/core/atan2.cpp
  src/core/sha256.cpp
  src/core/folder_lock.cpp
  src/core/output_file.cpp
  src/core/inert_text.cpp)
target_include_directories(l1andi_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(l1andi_core PUBLIC Eigen3::Eigen Threads::Threads)

add_library(l1andi_lti
  src/lti/state_space.cpp
  src/lti/lyapunov.cpp
  src/lti/l1_norm.cpp
  src/lti/hinf_norm.cpp
  src/lti/hankel.cpp)
target_link_libraries(l1andi_lti PUBLIC l1andi_core)

add_library(l1andi_analysis
  src/analysis/l1_design.cpp)
target_link_libraries(l1andi_analysis PUBLIC l1andi_lti l1andi_control)

# Airframes: atmosphere, aerodynamics/propulsion models, rigid body with CG offset, actuators,
# trim and linearisation.
add_library(l1andi_airframe
  src/airframe/atmosphere.cpp
  src/airframe/rigid_body.cpp
  src/airframe/airframe_model.cpp
  src/airframe/rcam.cpp
  src/airframe/actuators.cpp
  src/airframe/trim.cpp
  src/airframe/trim_ipopt.cpp
  src/airframe/linearise.cpp)
target_link_libraries(l1andi_airframe PUBLIC l1andi_core PRIVATE PkgConfig::IPOPT)

# Rate controllers (NDI, L1-ANDI, ANDI, L1, MRAC) and the projection operator. Knows nothing of
# airframes or files: the simulation supplies the nominal model f1, G1 each sample.
add_library(l1andi_control
  src/control/projection.cpp
  src/control/rate_controller.cpp
  src/control/outer_loop.cpp)
target_link_libraries(l1andi_control PUBLIC l1andi_core)

# Closed-loop simulation (plant + actuators + sampled controller, events, divergence detection).
add_library(l1andi_sim
  src/sim/closed_loop.cpp
  src/sim/closed_loop_modes.cpp
  src/sim/commands.cpp
  src/sim/metrics.cpp
  src/sim/metric_table.cpp
  src/sim/oscillation.cpp)
target_link_libraries(l1andi_sim PUBLIC l1andi_airframe l1andi_control)

# Campaign inputs: counter-based random streams (Random123 Philox, header-only) and dispersions.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
add_library(l1andi_campaign_spec
  src/campaign/random.cpp
  src/campaign/dispersion.cpp)
target_include_directories(l1andi_campaign_spec PRIVATE ${RANDOM123_INCLUDE_DIR})
target_link_libraries(l1andi_campaign_spec PUBLIC l1andi_control)

# Gain synthesis (l1andi tune): K_D, Gamma, Q under the L1-norm condition over the envelope, with
# NLopt (ISRES then COBYLA) and Ipopt back ends; uncertainty bounds from the CG envelope.
add_library(l1andi_tune
  src/tune/optimiser_nlopt.cpp
  src/tune/optimiser_ipopt.cpp
  src/tune/l1_tuning.cpp
  src/tune/envelope.cpp
  src/tune/uncertainty.cpp)
target_link_libraries(l1andi_tune PUBLIC l1andi_analysis l1andi_airframe l1andi_control
                      PRIVATE NLopt::nlopt PkgConfig::IPOPT)

# The `design` layer: JSON ⇄ typed inputs with JSON-pointer errors. Only it (and cli) read JSON.
# The design schema is compiled into the program (one source of truth, see design_file.hpp).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS designs/schema/design.schema.json)
file(READ designs/schema/design.schema.json L1ANDI_DESIGN_SCHEMA_JSON)
configure_file(include/l1andi/design/design_schema_text.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/l1andi/design/design_schema_text.hpp @ONLY)
find_package(valijson REQUIRED)
add_library(l1andi_design
  src/design/json_input.cpp
  src/design/lti_files.cpp
  src/design/design_file.cpp
  src/design/scenarios.cpp
  src/design/campaign_section.cpp
  src/design/campaign_settings.cpp
  src/design/plausibility.cpp
  src/design/tuning_section.cpp)
target_link_libraries(l1andi_design PUBLIC l1andi_analysis l1andi_airframe l1andi_control l1andi_sim
                      l1andi_campaign_spec
                      l1andi_tune nlohmann_json::nlohmann_json
                      PRIVATE valijson)

# Running a design's scenarios (trim once, fly, measure): simulate, campaigns, the tuner.
# Monte Carlo campaigns (docs/campaigns.md): the runner (threads, run order, the flyer and sink
# supplied by the caller), the typed results and the statistics (Boost.Math Clopper-Pearson).
# No file format and no design: report writes and reads the records, app flies the cases.
add_library(l1andi_campaign
  src/campaign/results.cpp
  src/campaign/runner.cpp
  src/campaign/statistics.cpp)
target_link_libraries(l1andi_campaign PUBLIC l1andi_campaign_spec l1andi_sim Boost::headers
                      Threads::Threads)
target_compile_options(l1andi_campaign PRIVATE -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow)

add_library(l1andi_app
  src/app/scenario_run.cpp
  src/app/tuning_closed_loop.cpp
  src/app/tuning_problem.cpp
  src/app/campaign_flyer.cpp)
target_link_libraries(l1andi_app PUBLIC l1andi_design l1andi_sim l1andi_campaign)

# The campaign-log reader and the JSON forms of the campaign's records (runs.jsonl is outside
# data: fuzzed, tests/fuzz) on their own, so that the fuzz build needs only the design layer.
add_library(l1andi_campaign_log
  src/report/run_log.cpp
  src/report/campaign_json.cpp)
target_link_libraries(l1andi_campaign_log PUBLIC l1andi_design l1andi_campaign)
target_compile_options(l1andi_campaign_log PRIVATE -Wno-array-bounds -Wno-restrict
                       -Wno-stringop-overflow)

# The main job (l1andi run): every stage from design to report.json and report.html. The git commit
# and build settings are recorded in the report's traceability block (configure-time values).
execute_process(COMMAND git -C ${CMAKE_CURRENT_SOURCE_DIR} rev-parse HEAD
                OUTPUT_VARIABLE L1ANDI_GIT_HEAD OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git -C ${CMAKE_CURRENT_SOURCE_DIR} diff --quiet HEAD
                RESULT_VARIABLE L1ANDI_GIT_DIRTY ERROR_QUIET OUTPUT_QUIET)
if(NOT L1ANDI_GIT_HEAD)
  set(L1ANDI_GIT_HEAD "unknown")
elseif(NOT L1ANDI_GIT_DIRTY EQUAL 0)
  set(L1ANDI_GIT_HEAD "${L1ANDI_GIT_HEAD}-dirty")
endif()
add_library(l1andi_job
  src/job/main_job.cpp
  src/job/html_report.cpp
  src/job/paper_claims.cpp
  src/job/bound_assumptions.cpp)
target_link_libraries(l1andi_job PUBLIC l1andi_campaign l1andi_app l1andi_report l1andi_tune)
# Optimiser versions for the traceability block: NLopt's CMake package, Ipopt's pkg-config.
target_compile_definitions(l1andi_job PRIVATE L1ANDI_NLOPT_VERSION="${NLopt_VERSION}"
                           L1ANDI_IPOPT_VERSION="${IPOPT_VERSION}")
set(L1ANDI_LTO_NOTE "")
if(L1ANDI_LTO_ACTIVE)
  set(L1ANDI_LTO_NOTE " -flto=auto (hot-path libraries)")
endif()
target_compile_definitions(l1andi_job PRIVATE L1ANDI_GIT_COMMIT="${L1ANDI_GIT_HEAD}"
                           L1ANDI_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
                           L1ANDI_CXX_FLAGS="${CMAKE_CXX_FLAGS_RELEASE} -Wall -Wextra -Wpedantic -ffp-contract=off${L1ANDI_LTO_NOTE}")
target_compile_options(l1andi_job PRIVATE -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow)

# The `report` layer: JSON results and atomic output files. Only it writes documents.
add_library(l1andi_report
  src/report/json_checks.cpp
  src/report/json_results.cpp
  src/report/simulation_results.cpp
  src/report/tune_json.cpp
  src/report/campaign_folder.cpp)
target_link_libraries(l1andi_report PUBLIC l1andi_analysis l1andi_airframe l1andi_app l1andi_tune
                      l1andi_campaign_log nlohmann_json::nlohmann_json)

add_executable(l1andi
  src/cli/main.cpp
  src/cli/simulate_command.cpp
  src/cli/campaign_command.cpp
  src/cli/run_command.cpp
  src/cli/tune_command.cpp)
l1andi_lto_objects(l1andi_core l1andi_airframe l1andi_control l1andi_sim l1andi_campaign_spec)
l1andi_lto_link(l1andi)
# GCC 12 reports -Warray-bounds/-Wrestrict false positives inside inlined nlohmann_json and
# libstdc++ string code (GCC bugs 105329, 106199); they are not in our code.
set(L1ANDI_JSON_WARNING_FIXES -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow)
target_compile_options(l1andi_design PRIVATE ${L1ANDI_JSON_WARNING_FIXES})
target_compile_options(l1andi_report PRIVATE ${L1ANDI_JSON_WARNING_FIXES})
target_compile_options(l1andi PRIVATE ${L1ANDI_JSON_WARNING_FIXES})
# MPI launcher of campaigns (`l1andi campaign … --mpi` under mpirun), when MPI is found (Debian:
# OpenMPI, already pulled in by Ipopt's MUMPS). Not in the sanitizer and fuzz builds. Link-order
# trap: Debian's sequential MUMPS (under Ipopt) defines a fake MPI_Init, so MPI::MPI_CXX is
# linked first, before every library that brings Ipopt in.
option(L1ANDI_MPI "Build the MPI campaign launcher when MPI is found" ON)
set(L1ANDI_MPI_ACTIVE OFF)
if(L1ANDI_MPI AND NOT L1ANDI_SANITIZE AND NOT L1ANDI_FUZZ)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(L1ANDI_MPI_ACTIVE ON)
    target_sources(l1andi PRIVATE src/cli/campaign_mpi.cpp)
    target_compile_definitions(l1andi PRIVATE L1ANDI_HAVE_MPI=1)
    target_link_libraries(l1andi PRIVATE MPI::MPI_CXX)
  endif()
endif()
message(STATUS "l1andi: MPI campaign launcher ${L1ANDI_MPI_ACTIVE}")
foreach(t IN ITEMS l1andi_design l1andi_report l1andi_campaign l1andi_campaign_log l1andi_job
                  l1andi_app l1andi)
  l1andi_pch(${t} <nlohmann/json.hpp> <Eigen/Core>)
endforeach()
target_link_libraries(l1andi PRIVATE l1andi_design l1andi_report l1andi_campaign l1andi_job
                      CLI11::CLI11)

# ---- Tests and benchmarks -----------------------------------------------------------------
if(L1ANDI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(L1ANDI_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(L1ANDI_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
