# A project outside gyrocal that links the installed gyrocal::estimators and
# fits a campaign from memory, without touching a file. Built and run by the
# test `InstalledPackage.ConsumerFitsInMemory` (tests/check_consumer.sh).
cmake_minimum_required(VERSION 3.18)
project(gyrocal_consumer LANGUAGES CXX)
find_package(gyrocal 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE gyrocal::estimators)
