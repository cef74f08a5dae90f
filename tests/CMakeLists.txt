find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module; each test file is one concept (see STYLE.md).
function(l1andi_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    L1ANDI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    L1ANDI_CLI_PATH="$<TARGET_FILE:l1andi>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

l1andi_add_test(lti_tests
  lti/state_space_test.cpp
  lti/lyapunov_test.cpp
  lti/l1_norm_closed_form_test.cpp)
target_link_libraries(lti_tests PRIVATE l1andi_lti)
