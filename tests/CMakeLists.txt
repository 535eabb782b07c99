find_package(GTest REQUIRED)
include(GoogleTest)

# One helper adds a test executable from tests/<name>.cpp.
function(gyrocal_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE gyrocal::report gyrocal::estimators gyrocal::io gyrocal::calib
    Ceres::ceres GTest::gtest_main gyrocal_warnings)
  target_compile_definitions(${name} PRIVATE
    GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GYROCAL_BINARY="$<TARGET_FILE:gyrocal>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

gyrocal_add_test(test_units)
gyrocal_add_test(test_model)
gyrocal_add_test(test_plausibility)
gyrocal_add_test(test_io)
gyrocal_add_test(test_noise)
gyrocal_add_test(test_simulate_compensate)
gyrocal_add_test(test_allan)
gyrocal_add_test(test_fit)
gyrocal_add_test(test_accept)
gyrocal_add_test(test_export)
gyrocal_add_test(test_robustness)
add_dependencies(test_robustness gyrocal)
gyrocal_add_test(test_cli)
add_dependencies(test_cli gyrocal)
add_dependencies(test_simulate_compensate gyrocal)

# The reader harness of the fuzzers, replayed on the inputs they found.
add_executable(test_fuzz_regressions test_fuzz_regressions.cpp ${PROJECT_SOURCE_DIR}/fuzz/harness.cpp)
target_link_libraries(test_fuzz_regressions PRIVATE gyrocal::io GTest::gtest_main gyrocal_warnings)
target_compile_definitions(test_fuzz_regressions PRIVATE GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_regressions DISCOVERY_TIMEOUT 60)

# The include graph has no upward arrows.
add_test(NAME Layers.NoUpwardIncludes COMMAND ${PROJECT_SOURCE_DIR}/tests/check_layers.sh)
# Another CMake project finds the installed package and fits from memory.
# Not under the sanitizers: the consumer is built without them.
if(NOT GYROCAL_SANITIZE)
  add_test(NAME InstalledPackage.ConsumerFitsInMemory
    COMMAND ${PROJECT_SOURCE_DIR}/tests/check_consumer.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(InstalledPackage.ConsumerFitsInMemory PROPERTIES TIMEOUT 600)
endif()
