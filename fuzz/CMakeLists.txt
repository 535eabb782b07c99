# libFuzzer targets (clang only): configure with CXX=clang++ -DGYROCAL_FUZZ=ON.
# scripts/fuzz does it all. The harness exercises report/'s writers too.
foreach(target csv plan spec limits raw_log triad_log imu_log export)
  add_executable(fuzz_${target} fuzz_${target}.cpp harness.cpp)
  target_link_libraries(fuzz_${target} PRIVATE gyrocal::report)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
