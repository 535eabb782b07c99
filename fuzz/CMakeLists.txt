# libFuzzer targets (clang only): configure with CXX=clang++ -DGYROCAL_FUZZ=ON.
# scripts/fuzz does it all.
foreach(target csv plan spec limits)
  add_executable(fuzz_${target} fuzz_${target}.cpp harness.cpp)
  target_link_libraries(fuzz_${target} PRIVATE gyrocal::io)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
