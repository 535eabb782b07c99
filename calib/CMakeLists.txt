add_library(gyrocal_calib
  accept.cpp
  atomic_file.cpp
  compensate.cpp
  csv.cpp
  export.cpp
  frames.cpp
  kinematics.cpp
  noise.cpp
  observations.cpp
  number.cpp
  params.cpp
  plan.cpp
  rate_series.cpp
  samples.cpp
  progress.cpp
  rng.cpp
  sha256.cpp
  simulate.cpp
  spec.cpp
  yaml_util.cpp
)
add_library(gyrocal::calib ALIAS gyrocal_calib)
target_include_directories(gyrocal_calib PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(gyrocal_calib PUBLIC cxx_std_17)
target_compile_definitions(gyrocal_calib PUBLIC GYROCAL_VERSION="${GYROCAL_VERSION}")
target_link_libraries(gyrocal_calib
  PUBLIC Eigen3::Eigen gyrocal::yaml nlohmann_json::nlohmann_json
  PRIVATE FastFloat::fast_float OpenSSL::Crypto gyrocal_warnings)
