// spec_record.h: what the registry keeps of one fitted spec file (a gyro's,
// a triad's or an IMU's), read through the io/ spec readers.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gyrocal::fleet {

// A parameter's state in the registry. kFixed: a value not measured, so no
// lot statistic takes it: held by the user's choice (--fix), or carried
// without a sigma (a fit without an Allan station carries its nominal's
// noise terms).
enum class ParamState { kValue, kNotSignificant, kUndetermined, kFixed };
const char* ParamStateName(ParamState s);  // value, not_significant, undetermined, fixed
ParamState ParseParamState(const std::string& text);

struct ParameterRow {
  std::string name;  // the spec key; a triad's "x.eps_K_ppm", an IMU's accelerometer "acc.x.bias_m_s2"
  std::optional<double> value, sigma;  // a not_significant term: the value and sigma of the fit that tested it
  ParamState state = ParamState::kValue;
  std::string unit;
};

// Whether a row holds a measured value (a value or a not-significant term's
// tested one): what the lot, chart and history statistics take.
inline bool Measured(const ParameterRow& r) {
  return r.value && (r.state == ParamState::kValue || r.state == ParamState::kNotSignificant);
}

struct SpecRecord {
  std::string path;    // as given, for messages
  std::string sensor;  // gyro, triad or imu
  std::string model, serial, lot;
  // ISO 8601 date of the test (provenance.test_date), or the date the fit
  // ran when the spec gives none; test_date_source says which.
  std::string test_date, test_date_source;
  std::string plan, plan_sha256;  // plan_sha256: of the plan file, when it is readable at add time
  std::string data_sha256;        // the provenance's data files' SHA-256s, space-separated, in file order
  std::vector<std::string> data_files;  // the provenance's data files, as the fit was given them
  std::string gyrocal_version;
  std::string bytes, sha256;      // the spec file as it is, and its SHA-256
  std::vector<ParameterRow> parameters;
};

// Throws Error(file, line, what) for a file the spec readers refuse, a
// spec without provenance (a nominal, not a calibration), without a serial,
// or with a test date that is not an ISO 8601 date. `lot` (--lot) wins over
// the spec's provenance.lot.
SpecRecord ReadSpecRecord(const std::string& path, const std::string& lot);

// The days since 1970-01-01 of an ISO 8601 date or date-time
// ("2025-01-10", "2025-01-10T08:00:00Z"; the time of day is dropped), or
// none for any other text. And a day number as YYYY-MM-DD.
std::optional<int64_t> DaysOfIsoDate(const std::string& text);
std::string IsoDateOfDays(int64_t days);

}  // namespace gyrocal::fleet
