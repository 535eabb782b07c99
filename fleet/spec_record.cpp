#include "fleet/spec_record.h"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "calib/error.h"
#include "calib/imu.h"
#include "calib/params.h"
#include "calib/calibration.h"
#include "io/calibration_io.h"
#include "io/sha256.h"

namespace gyrocal::fleet {

const char* ParamStateName(ParamState s) {
  switch (s) {
    case ParamState::kValue: return "value";
    case ParamState::kNotSignificant: return "not_significant";
    case ParamState::kUndetermined: return "undetermined";
    case ParamState::kFixed: return "fixed";
  }
  return "value";
}

ParamState ParseParamState(const std::string& text) {
  for (ParamState s : {ParamState::kValue, ParamState::kNotSignificant, ParamState::kUndetermined, ParamState::kFixed})
    if (text == ParamStateName(s)) return s;
  throw Error("the fleet database holds an unknown parameter state '" + text + "'");
}

// Howard Hinnant's days_from_civil: exact for the proleptic Gregorian calendar.
std::optional<int64_t> DaysOfIsoDate(const std::string& text) {
  int y = 0, m = 0, d = 0, n = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2d%n", &y, &m, &d, &n) != 3 || n != 10) return std::nullopt;
  if (text.size() > 10 && text[10] != 'T' && text[10] != ' ') return std::nullopt;
  static const int kDaysIn[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (m < 1 || m > 12 || d < 1 || d > kDaysIn[m - 1] || (m == 2 && d == 29 && !leap)) return std::nullopt;
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int64_t yoe = y - era * 400;
  const int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

std::string IsoDateOfDays(int64_t z) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const int64_t doe = z - era * 146097;
  const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const int64_t mp = (5 * doy + 2) / 153;
  const int64_t d = doy - (153 * mp + 2) / 5 + 1;
  const int64_t m = mp < 10 ? mp + 3 : mp - 9;
  char b[16];
  std::snprintf(b, sizeof b, "%04d-%02d-%02d", static_cast<int>(yoe + era * 400 + (m <= 2)), static_cast<int>(m),
                static_cast<int>(d));
  return b;
}

namespace {

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, 0, "cannot read the spec file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Sha256OfText(const std::string& bytes) {
  Sha256 h;
  h.Update(bytes.data(), bytes.size());
  return h.HexDigest();
}

ParameterRow RowOf(const std::string& name, const Estimate& e, const std::string& unit) {
  ParameterRow r{name, e.value, e.sigma, ParamState::kValue, unit};
  if (e.undetermined) {
    r.state = ParamState::kUndetermined;
    r.value.reset();
    r.sigma.reset();
  } else if (e.not_significant) {
    r.state = ParamState::kNotSignificant;
    r.value = e.tested_value;
    r.sigma = e.tested_sigma;
  } else if (e.fixed || !e.sigma) {
    r.state = ParamState::kFixed;
    r.sigma.reset();
  }
  return r;
}

// One gyro's parameters and noise terms; a triad's gyro with its prefix
// and the triad's names (ia angles for theta_x/theta_y, unit-axis g-terms).
void AddGyroRows(const Spec& spec, int axis, std::vector<ParameterRow>* rows) {
  const std::string prefix = axis < 0 ? "" : std::string(kTriadAxisNames[axis]) + ".";
  std::array<Estimate, 2> ia{};
  if (axis >= 0) ia = IaEstimates(spec);
  for (int k = 0; k < static_cast<int>(kParams.size()); ++k) {
    const Estimate& e = spec.parameters[k];
    if (TermAbsent(k, e)) continue;
    if (axis < 0) {
      rows->push_back(RowOf(kParams[k].key, e, kParams[k].unit));
      continue;
    }
    const std::string key = kParams[k].key;
    // IaEstimates gives (ia_<IRX>, ia_<IRY>): theta_y's and theta_x's.
    const Estimate& use = key == "theta_y_mrad" ? ia[0] : key == "theta_x_mrad" ? ia[1] : e;
    rows->push_back(RowOf(prefix + TriadKey(axis, k), use, kParams[k].unit));
  }
  // The thermal lag, a parameter outside the model's blocks (a single
  // gyro's: a triad's spec has none).
  if (spec.thermal_lag) rows->push_back(RowOf(prefix + kThermalLag.key, *spec.thermal_lag, kThermalLag.unit));
  for (size_t i = 0; i < kNoise.size(); ++i) {
    const Estimate& e = spec.noise[i];
    if (!e.undetermined && !e.sigma && e.value == 0.0) continue;  // not in the model
    rows->push_back(RowOf(prefix + kNoise[i].key, e, kNoise[i].unit));
  }
}

// The unit of an accelerometer key from its suffix (the spec gives some).
std::string AccelUnit(const std::string& key, const nlohmann::json& entry) {
  if (entry.contains("unit") && entry["unit"].is_string()) return entry["unit"];
  return AccelParamUnitOfKey(key);
}

// An IMU spec's accelerometer parameters: axes.<x|y|z>.parameters.<key>.
void AddAccelRows(const std::string& json_text, std::vector<ParameterRow>* rows) {
  const nlohmann::json acc = nlohmann::json::parse(json_text);
  if (!acc.contains("axes") || !acc["axes"].is_object()) return;
  for (const auto& [axis, body] : acc["axes"].items()) {
    if (!body.contains("parameters") || !body["parameters"].is_object()) continue;
    for (const auto& [key, entry] : body["parameters"].items()) {
      if (!entry.is_object() || !entry.contains("value") || !entry["value"].is_number()) continue;
      ParameterRow r{"acc." + axis + "." + key, entry["value"].get<double>(), std::nullopt, ParamState::kValue,
                     AccelUnit(key, entry)};
      if (entry.contains("sigma") && entry["sigma"].is_number()) r.sigma = entry["sigma"].get<double>();
      if (!r.sigma) r.state = ParamState::kFixed;
      rows->push_back(r);
    }
  }
}

void AddTriadRows(const TriadSpec& t, SpecRecord* r) {
  for (int a = 0; a < kTriadAxes; ++a) AddGyroRows(t.axes[a], a, &r->parameters);
  static const char* kPairs[] = {"xy", "xz", "yz"};  // named as calib/accept.h JudgeTriad's rows
  for (int p = 0; p < 3; ++p)
    if (t.inter_axis_angles_deg[p].sigma)  // derived values without a sigma are the nominal 90
      r->parameters.push_back(
          RowOf(std::string("inter_axis_angle_") + kPairs[p] + "_deg", t.inter_axis_angles_deg[p], "deg"));
  for (const auto& [key, text] : t.extra)
    if (key == "accelerometer") AddAccelRows(text, &r->parameters);
}

// A data file's SHA-256 as the registry keys a log by: 64 hex digits. A
// spec written by hand with one unquoted reads as a number ("1.0"), and
// two such logs would be one.
void RequireSha256(const std::string& sha, const std::string& path) {
  const bool hex = sha.size() == 64 && sha.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos;
  if (!hex)
    throw Error(path, 0, "provenance.data's sha256 " + QuotedField(sha) +
                             " is not a SHA-256 (64 hex digits; quoted in YAML, or a number reads as one); not "
                             "registered");
}

void SetProvenance(const Spec& spec, const std::string& path, SpecRecord* r) {
  if (!spec.provenance)
    throw Error(path, 0, "not a calibration: the spec has no provenance section (a nominal spec?); register fitted specs");
  const ProvenanceSection& p = *spec.provenance;
  r->plan = p.plan;
  std::ifstream plan(p.plan, std::ios::binary);
  if (!p.plan.empty() && plan) r->plan_sha256 = Sha256OfFile(p.plan);
  for (const auto& d : p.data) {
    RequireSha256(d.sha256, path);
    r->data_sha256 += (r->data_sha256.empty() ? "" : " ") + d.sha256;
    r->data_files.push_back(d.file);
  }
  r->gyrocal_version = p.gyrocal_version;
  r->test_date = p.test_date;
  r->test_date_source = p.test_date_source;
  if (r->test_date.empty()) {
    r->test_date = p.time_utc.substr(0, 10);
    r->test_date_source = "the date of the fit (the spec gives no test date)";
  }
  if (!DaysOfIsoDate(r->test_date))
    throw Error(path, 0, "the test date " + QuotedField(r->test_date) + " is not an ISO 8601 date (YYYY-MM-DD)");
  // A test dated after the fit of its data (a day's slack for a local date)
  // would put it last in every history and drift.
  const std::optional<int64_t> fitted = DaysOfIsoDate(p.time_utc.substr(0, 10));
  if (r->test_date < "1950-01-01")
    throw Error(path, 0, "the test date " + QuotedField(r->test_date) + " is before 1950-01-01: a typo");
  if (fitted && *DaysOfIsoDate(r->test_date) > *fitted + 1)
    throw Error(path, 0, "the test date " + QuotedField(r->test_date) + " is after the spec was fitted (" +
                             p.time_utc.substr(0, 10) + "): a test is dated when it ran");
}

// A name prints on one line of a table and a chart: no line break, tab or
// other control character, and not blank.
void RefuseBadName(const std::string& path, const std::string& what, const std::string& name) {
  const std::string problem = UnitNameProblem(name);
  if (!problem.empty()) throw Error(path, 0, what + " " + QuotedField(name) + " " + problem);
}

}  // namespace

SpecRecord ReadSpecRecord(const std::string& path, const std::string& lot) {
  SpecRecord r;
  r.path = path;
  const Calibration c = ReadCalibration(path);
  const Spec& identity = c.Identity();
  r.sensor = c.sensor == Sensor::kSingle ? "gyro" : SensorName(c.sensor);  // the registry's names
  if (c.sensor == Sensor::kSingle)
    AddGyroRows(c.gyro, -1, &r.parameters);
  else
    AddTriadRows(c.triad, &r);
  r.model = identity.gyro_model;
  r.serial = identity.gyro_serial;
  if (r.serial.empty()) throw Error(path, 0, "the spec names no serial (gyro.serial; fit --serial S)");
  SetProvenance(identity, path, &r);
  r.bytes = FileBytes(path);
  r.sha256 = Sha256OfText(r.bytes);
  r.lot = lot.empty() ? identity.provenance->lot : lot;  // SetProvenance refused a spec without one
  RefuseBadName(path, "the serial", r.serial);
  RefuseBadName(path, "the model", r.model);
  RefuseBadName(path, "the lot", r.lot);
  return r;
}

}  // namespace gyrocal::fleet
