cmake_minimum_required(VERSION 3.18)
project(gyrocal VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GYROCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GYROCAL_BUILD_TESTS "Build the tests" ON)
option(GYROCAL_BUILD_BENCH "Build the benchmarks" ON)
option(GYROCAL_FUZZ "Build the libFuzzer targets (clang)" OFF)
# The Python bindings (python/), where pybind11 is found; not under the
# sanitizers (the Python host is not instrumented).
option(GYROCAL_PYTHON "Build the Python bindings" ON)
if(GYROCAL_PYTHON AND NOT GYROCAL_SANITIZE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the libraries go into a shared module too
endif()
if(GYROCAL_FUZZ)
  # Coverage instrumentation for everything the fuzz targets link.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(GYROCAL_SANITIZE)
  # UndefinedBehaviorSanitizer's checks of arithmetic and bounds (overflow,
  # shifts, division by zero, array bounds, bool and enum loads, a float
  # cast out of its integer's range: a hostile number's road to UB), not
  # those of every pointer use (null, alignment, pointer-overflow,
  # object-size, vptr, nonnull): AddressSanitizer stops at a bad pointer
  # itself, and those checks were 40% of the build and, with their data
  # relocated at each start, half of each sanitized process's start.
  set(GYROCAL_SANITIZERS address,undefined,float-cast-overflow)
  set(GYROCAL_UNCHECKED alignment,null,pointer-overflow,object-size,vptr,nonnull-attribute,returns-nonnull-attribute)
  add_compile_options(-fsanitize=${GYROCAL_SANITIZERS} -fno-sanitize=${GYROCAL_UNCHECKED} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  # Not position-independent: a sanitized executable starts in half the time
  # without its millions of relative relocations (the tests start ~10^4).
  add_link_options(-fsanitize=${GYROCAL_SANITIZERS} -no-pie)
  # Under AddressSanitizer Eigen stops trusting malloc's 16-byte alignment and
  # allocates with its own offset blocks, while the Ceres library (built
  # without it) frees matrices with plain free: one Eigen template compiled
  # both ways is a bad free. glibc's and ASan's malloc both align to 16.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(FastFloat REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/GyrocalLibrary.cmake)
# Headers install under include/gyrocal and are included by their folder
# ("calib/model.h"), in the tree and installed alike.
set(GYROCAL_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/gyrocal)

add_library(gyrocal_warnings INTERFACE)
target_compile_options(gyrocal_warnings INTERFACE $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic>)

# The version, in one generated header that only its users include.
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/generated/gyrocal/version.h @ONLY)
add_library(gyrocal_version INTERFACE)
target_include_directories(gyrocal_version INTERFACE
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# One library per folder, each including only the layers below it:
#   calib <- io <- estimators <- report <- cli, python; fleet (the registry) over io and estimators, under cli;
#   pipeline (a calibration run from files) over io and estimators, under cli and python
add_subdirectory(calib)
add_subdirectory(io)
add_subdirectory(estimators)
add_subdirectory(report)
add_subdirectory(fleet)
add_subdirectory(pipeline)
add_subdirectory(cli)
if(GYROCAL_PYTHON AND NOT GYROCAL_SANITIZE)
  add_subdirectory(python)
endif()
if(GYROCAL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GYROCAL_FUZZ)
  add_subdirectory(fuzz)
endif()
if(GYROCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# find_package(gyrocal) for other CMake projects.
install(TARGETS gyrocal_version gyrocal_warnings EXPORT gyrocalTargets)
install(FILES ${PROJECT_BINARY_DIR}/generated/gyrocal/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gyrocal)
install(EXPORT gyrocalTargets NAMESPACE gyrocal:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyrocal)
configure_package_config_file(cmake/gyrocalConfig.cmake.in ${PROJECT_BINARY_DIR}/gyrocalConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyrocal)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gyrocalConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gyrocalConfig.cmake ${PROJECT_BINARY_DIR}/gyrocalConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gyrocal)
