# The tests mirror the library folders: tests/calib, tests/io,
# tests/estimators, tests/report, tests/fleet, tests/pipeline, and tests/cli
# for the program end to end.
find_package(GTest REQUIRED)
include(GoogleTest)

# One helper adds a test executable from tests/<folder>/<name>.cpp. With
# GYROCAL_ONE_TEST_BINARY (the sanitizer pass of scripts/test) every test
# goes into one executable, gyrocal_tests: one link instead of thirty.
option(GYROCAL_ONE_TEST_BINARY "Build the C++ tests as one executable" OFF)
if(GYROCAL_ONE_TEST_BINARY)
  add_executable(gyrocal_tests)
  target_include_directories(gyrocal_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(gyrocal_tests PRIVATE gyrocal::pipeline gyrocal::report gyrocal::estimators gyrocal::io
    gyrocal::calib Ceres::ceres GTest::gtest_main gyrocal_warnings)
  target_compile_definitions(gyrocal_tests PRIVATE
    GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GYROCAL_BINARY="$<TARGET_FILE:gyrocal>")
  add_dependencies(gyrocal_tests gyrocal)
  gyrocal_precompile(gyrocal_tests <gtest/gtest.h> <Eigen/Dense> <nlohmann/json.hpp> <filesystem> <fstream>)
  gtest_discover_tests(gyrocal_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
endif()
function(gyrocal_add_test folder name)
  if(GYROCAL_ONE_TEST_BINARY)
    target_sources(gyrocal_tests PRIVATE ${folder}/${name}.cpp ${ARGN})
    return()
  endif()
  add_executable(${name} ${folder}/${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # test_helpers.h, fit_fixtures.h
  target_link_libraries(${name} PRIVATE gyrocal::pipeline gyrocal::report gyrocal::estimators gyrocal::io
    gyrocal::calib Ceres::ceres GTest::gtest_main gyrocal_warnings)
  target_compile_definitions(${name} PRIVATE
    GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GYROCAL_BINARY="$<TARGET_FILE:gyrocal>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

gyrocal_add_test(calib test_units)
gyrocal_add_test(calib test_model)
gyrocal_add_test(calib test_noise)
gyrocal_add_test(calib test_outliers)
gyrocal_add_test(calib test_frozen)
gyrocal_add_test(calib test_plausibility)
gyrocal_add_test(calib test_accept)
gyrocal_add_test(calib test_thermal_limits)
gyrocal_add_test(calib test_triad)
gyrocal_add_test(calib test_simulate_compensate)
gyrocal_add_test(io test_spec_io)
gyrocal_add_test(io test_plan_io)
gyrocal_add_test(io test_csv)
gyrocal_add_test(io test_number)
gyrocal_add_test(io test_reader_errors)
gyrocal_add_test(io test_log_import)
gyrocal_add_test(io test_progress)
gyrocal_add_test(io test_chamber_column)
# The readers' fuzz harness, replayed on the inputs the fuzzers found.
gyrocal_add_test(io test_fuzz_regressions ${PROJECT_SOURCE_DIR}/fuzz/harness.cpp)
if(GYROCAL_ONE_TEST_BINARY)
  target_include_directories(gyrocal_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
else()
  target_include_directories(test_fuzz_regressions PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
endif()
gyrocal_add_test(estimators test_fit)
gyrocal_add_test(estimators test_term_selection)
gyrocal_add_test(estimators test_thermal_hysteresis)
gyrocal_add_test(estimators test_nominal_place)
gyrocal_add_test(estimators test_fit_honesty)
gyrocal_add_test(estimators test_state_space_whitening)
gyrocal_add_test(estimators test_mems_noise)
gyrocal_add_test(estimators test_false_alarms)
gyrocal_add_test(estimators test_imu_fit)
gyrocal_add_test(estimators test_allan)
gyrocal_add_test(estimators test_allan_covariance)
gyrocal_add_test(estimators test_small_least_squares)
gyrocal_add_test(estimators test_jacobians)
gyrocal_add_test(estimators test_plan_design)
gyrocal_add_test(estimators test_thermal_lag)
gyrocal_add_test(estimators test_sensor_lag)
gyrocal_add_test(report test_export)
gyrocal_add_test(report test_rounding)
gyrocal_add_test(report test_parameter_table)
gyrocal_add_test(report test_thermal_sheet)
gyrocal_add_test(cli test_cli)
gyrocal_add_test(cli test_robustness)
gyrocal_add_test(cli test_faults)
gyrocal_add_test(cli test_thermal_lag_cli)
gyrocal_add_test(cli test_chamber_column_cli)
gyrocal_add_test(cli test_triad_cli)
gyrocal_add_test(cli test_triad_outputs_cli)
gyrocal_add_test(cli test_own_log_cli)
gyrocal_add_test(cli test_imu_cli)
gyrocal_add_test(cli test_import_cli)
gyrocal_add_test(cli test_plan_design_cli)
gyrocal_add_test(cli test_thermal_cli)
gyrocal_add_test(cli test_spec_dispatch_cli)
# Hostile input (issue: nothing crashes, hangs, destroys a file or passes a wrong result).
gyrocal_add_test(io test_output_set)
gyrocal_add_test(io test_strict_readers)
gyrocal_add_test(report test_escaping)
gyrocal_add_test(cli test_outputs_cli)
gyrocal_add_test(cli test_hostile_imu)
gyrocal_add_test(cli test_hostile_triad)
gyrocal_add_test(cli test_hostile_corpus)
# The fit, plan check, simulation and import from files (pipeline/): the dispatch on
# the sensor kind the program and Python share.
gyrocal_add_test(pipeline test_fit_files)
gyrocal_add_test(pipeline test_plan_check_files)
gyrocal_add_test(pipeline test_simulate_files)
gyrocal_add_test(pipeline test_import_files)
# The fleet registry (fleet/): its statistics, and the program's fleet commands on simulated lots.
gyrocal_add_test(fleet test_fleet_statistics)
if(GYROCAL_ONE_TEST_BINARY)
  target_link_libraries(gyrocal_tests PRIVATE gyrocal::fleet)
else()
  target_link_libraries(test_fleet_statistics PRIVATE gyrocal::fleet)
endif()
add_test(NAME Fleet.Commands COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
         ${PROJECT_SOURCE_DIR}/tests/fleet/test_fleet_commands.py)
add_test(NAME Fleet.PostgreSQL COMMAND /usr/bin/python3 -m pytest -q -rs -p no:cacheprovider
         ${PROJECT_SOURCE_DIR}/tests/fleet/test_fleet_postgresql.py)
set_tests_properties(Fleet.Commands Fleet.PostgreSQL PROPERTIES TIMEOUT 300 ENVIRONMENT
  "GYROCAL_BINARY=$<TARGET_FILE:gyrocal>;GYROCAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# The longest test starts first: on a fresh clone ctest has no timings to
# order by, and last in the list it ran alone at the end of the run.
set_tests_properties(Fleet.Commands PROPERTIES COST 1000)
# The tests that run the program need it built first.
if(NOT GYROCAL_ONE_TEST_BINARY)
  foreach(t test_thermal_cli test_chamber_column_cli test_plan_design_cli test_outputs_cli test_hostile_imu test_hostile_triad test_hostile_corpus test_import_cli test_imu_cli test_triad_cli test_triad_outputs_cli test_own_log_cli test_faults test_simulate_compensate test_cli test_robustness)
    add_dependencies(${t} gyrocal)
  endforeach()
endif()

# The include graph has no upward arrows.
add_test(NAME Layers.NoUpwardIncludes COMMAND ${PROJECT_SOURCE_DIR}/tests/check_layers.sh)
# Each subcommand file stays short: options, a library call, printing.
add_test(NAME Layers.SubcommandsStayShort COMMAND ${PROJECT_SOURCE_DIR}/tests/check_cli_size.sh)
# The Python bindings against the program (python/), where they are built.
# A test per file (Python.Bindings is test_bindings.py), so that ctest runs
# them side by side.
if(GYROCAL_PYTHON_BUILT)
  file(GLOB python_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(py ${python_tests})
    get_filename_component(stem ${py} NAME_WE)
    string(REGEX REPLACE "^test_" "" stem ${stem})
    set(name Python.${stem})
    if(stem STREQUAL "bindings")
      set(name Python.Bindings)
    endif()
    add_test(NAME ${name} COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${py})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GYROCAL_BINARY=$<TARGET_FILE:gyrocal>;GYROCAL_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
    if(name STREQUAL "Python.Bindings")
      set_tests_properties(${name} PROPERTIES COST 500)  # the longest of the Release pass: first
    endif()
  endforeach()
endif()
# Every relative link of the README and docs/ reaches a file.
add_test(NAME Docs.EveryLinkReachesAFile COMMAND ${PROJECT_SOURCE_DIR}/tests/check_doc_links.sh)
# Another CMake project finds the installed package and fits from memory.
# Not under the sanitizers: the consumer is built without them.
if(NOT GYROCAL_SANITIZE)
  add_test(NAME InstalledPackage.ConsumerFitsInMemory
    COMMAND ${PROJECT_SOURCE_DIR}/tests/check_consumer.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(InstalledPackage.ConsumerFitsInMemory PROPERTIES TIMEOUT 600)
endif()
