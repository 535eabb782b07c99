# gyrocal::io: every file format. The data CSV (its fast paths private), rate
# series, plan, spec, limits and Allan-table files, simulated and compensated
# CSV output, and the plumbing they share: SHA-256, atomic writes, progress.
gyrocal_library(io PRECOMPILE <nlohmann/json.hpp> <yaml-cpp/yaml.h> INTERNAL_HEADERS decimal.h delimiter_index.h data_batch_reader.h SOURCES
  allan_table.cpp
  atomic_file.cpp
  calibration_io.cpp
  compensate_csv.cpp
  compensate_triad_csv.cpp
  csv.cpp
  finite_tree.cpp
  limits_io.cpp
  equipment_io.cpp
  imu_io.cpp
  imu_spec_io.cpp
  log_import.cpp
  number.cpp
  observations_io.cpp
  own_logs.cpp
  plan_io.cpp
  progress.cpp
  raw_log.cpp
  rate_series.cpp
  sha256.cpp
  simulate_csv.cpp
  spec_io.cpp
  spec_sections_json.cpp
  triad_spec_io.cpp
  triad_import.cpp
  yaml_util.cpp
)
# yaml-cpp 0.7 exports a plain `yaml-cpp` target; yaml_util.h exposes its types.
# fast_float is header-only and private: nothing of it for an installed
# consumer to find.
target_link_libraries(gyrocal_io PUBLIC gyrocal::calib yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:FastFloat::fast_float> OpenSSL::Crypto)
