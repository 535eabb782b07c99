cmake_minimum_required(VERSION 3.18)
project(gyrocal VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GYROCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GYROCAL_BUILD_BENCH "Build the benchmarks" ON)
option(GYROCAL_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(GYROCAL_FUZZ)
  # Coverage instrumentation for everything the fuzz targets link.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(GYROCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(FastFloat REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(OpenSSL REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# yaml-cpp 0.7 exports a plain `yaml-cpp` target: wrap it once.
add_library(gyrocal_yaml INTERFACE)
target_link_libraries(gyrocal_yaml INTERFACE yaml-cpp)
add_library(gyrocal::yaml ALIAS gyrocal_yaml)

add_library(gyrocal_warnings INTERFACE)
target_compile_options(gyrocal_warnings INTERFACE -Wall -Wextra -Wpedantic)

set(GYROCAL_VERSION ${PROJECT_VERSION})

add_subdirectory(calib)
add_subdirectory(estimators)
add_subdirectory(cli)
if(GYROCAL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GYROCAL_FUZZ)
  add_subdirectory(fuzz)
endif()

enable_testing()
add_subdirectory(tests)
