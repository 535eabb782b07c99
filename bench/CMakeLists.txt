find_package(benchmark REQUIRED)

add_executable(gyrocal_bench bench_io_sim.cpp)
target_link_libraries(gyrocal_bench PRIVATE gyrocal::io benchmark::benchmark gyrocal_warnings)

add_executable(gyrocal_validate_fit validate_fit.cpp)
target_link_libraries(gyrocal_validate_fit PRIVATE gyrocal::estimators gyrocal::io gyrocal_warnings)
target_compile_definitions(gyrocal_validate_fit PRIVATE GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(gyrocal_bench_allan bench_allan.cpp)
target_link_libraries(gyrocal_bench_allan PRIVATE gyrocal::estimators gyrocal::io gyrocal_warnings)

add_executable(gyrocal_make_controller_log make_controller_log.cpp)
target_link_libraries(gyrocal_make_controller_log PRIVATE gyrocal::io gyrocal_warnings)

# Honesty (rms of normalized errors) and efficiency (sigma / bound) of the fit
# over many seeds, with white, Gauss-Markov and independent flicker noise.
add_executable(gyrocal_fit_honesty fit_honesty.cpp)
target_link_libraries(gyrocal_fit_honesty PRIVATE gyrocal::estimators gyrocal::io gyrocal_warnings)
target_include_directories(gyrocal_fit_honesty PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # independent_noise.h
target_compile_definitions(gyrocal_fit_honesty PRIVATE GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Plan check and fit times with correlated noise as the bins grow (dense
# covariance, then its state-space form).
add_executable(gyrocal_bench_covariance bench_covariance.cpp)
target_link_libraries(gyrocal_bench_covariance PRIVATE gyrocal::estimators gyrocal::io gyrocal_warnings)
target_compile_definitions(gyrocal_bench_covariance PRIVATE GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Noise identification over many seeds of a MEMS-like log (docs/allan.md).
add_executable(gyrocal_noise_honesty noise_honesty.cpp)
target_link_libraries(gyrocal_noise_honesty PRIVATE gyrocal::estimators gyrocal::io gyrocal_warnings)
target_include_directories(gyrocal_noise_honesty PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # independent_noise.h

# The triad fit over many seeds: rms z, sigma over the Cramer-Rao bound, the
# g-terms' false alarms (docs/triad.md).
add_executable(gyrocal_triad_honesty triad_honesty.cpp)
target_link_libraries(gyrocal_triad_honesty PRIVATE gyrocal::estimators gyrocal::io gyrocal_warnings)
target_include_directories(gyrocal_triad_honesty PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # independent_noise.h
target_compile_definitions(gyrocal_triad_honesty PRIVATE GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The IMU without a table over many simulated hand sessions (docs/imu.md);
# also writes one session for the demo.
add_executable(gyrocal_imu_honesty imu_honesty.cpp)
target_link_libraries(gyrocal_imu_honesty PRIVATE gyrocal::estimators gyrocal::io gyrocal_warnings)

# The false-alarm rate of every warning of the fit on white-noise runs of
# each shipped plan (docs/fit.md).
add_executable(gyrocal_warning_rates warning_rates.cpp)
target_link_libraries(gyrocal_warning_rates PRIVATE gyrocal::estimators gyrocal::io gyrocal_warnings)
target_include_directories(gyrocal_warning_rates PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # independent_noise.h
target_compile_definitions(gyrocal_warning_rates PRIVATE GYROCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The fleet statistics' interval coverage by Monte Carlo (docs/fleet.md).
add_executable(gyrocal_fleet_coverage fleet_coverage.cpp)
target_link_libraries(gyrocal_fleet_coverage PRIVATE gyrocal::fleet gyrocal_warnings)
