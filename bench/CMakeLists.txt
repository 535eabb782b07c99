add_executable(gyrocal_bench bench_io_sim.cpp)
target_link_libraries(gyrocal_bench PRIVATE gyrocal::calib benchmark::benchmark gyrocal_warnings)
