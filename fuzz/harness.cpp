#include "harness.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "calib/accept.h"
#include "io/calibration_io.h"
#include "io/csv.h"
#include "io/data_batch_reader.h"
#include "calib/error.h"
#include "calib/plan.h"
#include "io/rate_series.h"
#include "calib/spec.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/limits_io.h"
#include "io/imu_io.h"
#include "io/log_import.h"
#include "io/raw_log.h"
#include "io/triad_import.h"
#include "io/triad_spec_io.h"
#include "report/acceptance_report.h"
#include "report/export.h"
#include "report/import_plot.h"
#include "report/import_summary.h"
#include "report/spec_sheet.h"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

namespace gyrocal::fuzz {

namespace {

// A per-process scratch file in /dev/shm (or /tmp).
const std::string& Scratch() {
  static const std::string path = [] {
    const char* dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    return std::string(dir) + "/gyrocal_fuzz_" + std::to_string(::getpid());
  }();
  return path;
}

const std::string& WriteScratch(const uint8_t* data, size_t size) {
  const std::string& p = Scratch();
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (f) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return p;
}

template <typename F>
void Expect(F&& f) {
  try {
    f();
  } catch (const Error&) {
    // A clear input error: expected for most inputs.
  }
}

// What a read gave: the values in order, then the error message if any.
struct Outcome {
  std::vector<double> values;
  std::string error;
  bool operator==(const Outcome& o) const {
    return error == o.error && values.size() == o.values.size() &&
           (values.empty() || std::memcmp(values.data(), o.values.data(), values.size() * sizeof(double)) == 0);
  }
};

template <typename F>
Outcome Record(F&& f) {
  Outcome out;
  try {
    f(&out.values);
  } catch (const Error& e) {
    out.error = e.what();
  }
  return out;
}

// Two ways to one result must agree, bit for bit and error for error.
void MustAgree(const Outcome& a, const Outcome& b, const char* what) {
  if (a == b) return;
  std::fprintf(stderr, "fuzz: %s disagree: '%s' (%zu values) against '%s' (%zu values)\n", what, a.error.c_str(),
               a.values.size(), b.error.c_str(), b.values.size());
  std::abort();
}

}  // namespace

void ReadCsvBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  // Row by row, and in batches where the reader takes them: the same rows.
  const Outcome rows = Record([&](std::vector<double>* v) {
    DataBatchReader r(p);
    DataRow row;
    while (r.Next(&row)) {
      v->push_back(row.time_s);
      v->push_back(row.output);
    }
  });
  const Outcome batches = Record([&](std::vector<double>* v) {
    DataBatchReader r(p);
    DataRow row;
    std::string station;
    double t[7], y[7];
    for (;;) {
      const size_t k = r.NextBatch(t, y, station, 7);
      for (size_t i = 0; i < k; ++i) {
        v->push_back(t[i]);
        v->push_back(y[i]);
      }
      if (k > 0) continue;
      if (!r.Next(&row)) break;
      v->push_back(row.time_s);
      v->push_back(row.output);
      station = std::string(row.station);
    }
  });
  MustAgree(rows, batches, "Next and NextBatch");
  // The rate series read in one piece, and in pieces of a few bytes by two
  // threads: the same series or the same error.
  auto series = [&](int64_t piece) {
    return Record([&](std::vector<double>* v) {
      const RateSeries s = ReadRateSeries(p, std::nullopt, 1.0, piece);
      v->assign(s.rate().begin(), s.rate().end());
      v->push_back(s.tau0_s);
      v->push_back(static_cast<double>(s.first_line));
    });
  };
  MustAgree(series(int64_t{1} << 40), series(48), "one piece and many");
}

void ReadPlanBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] {
    const Plan plan = ReadPlan(p);
    (void)PlanToYaml(plan);  // what was read can be written
  });
}

void ReadSpecBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] {
    const Spec s = ReadSpec(p);
    (void)SpecToText(s, SpecFormat::kYaml);
    (void)SpecToText(s, SpecFormat::kJson);
  });
}

void ReadLimitsBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] { (void)ReadLimits(p); });
}

namespace {

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz: %s\n", what.c_str());
  std::abort();
}

// A plan of the harness's own, written once beside the scratch file.
Plan PlanOf(const char* name, const char* text) {
  const std::string path = Scratch() + "_" + name + ".yaml";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fputs(text, f);
    std::fclose(f);
  }
  Plan plan = ReadPlan(path);
  std::remove(path.c_str());
  return plan;
}

const Plan& SinglePlan() {
  static const Plan plan = PlanOf("single", R"(gyrocal_plan: 1
name: fuzz import
site: {latitude_deg: 45}
sample_rate_hz: 10
T_ref_C: 25
settle_s: 0
stations:
  - {id: a, mount: {IRA: up, IRX: east}, table_rate_deg_s: 10, duration_s: 1}
  - {id: b, mount: {IRA: up, IRX: east}, table_rate_deg_s: -10, duration_s: 1}
  - {id: c, mount: {IRA: up, IRX: east}, duration_s: 1}
)");
  return plan;
}

const Plan& TriadPlan() {
  static const Plan plan = PlanOf("triad", R"(gyrocal_plan: 1
sensor: triad
name: fuzz triad import
site: {latitude_deg: 45}
sample_rate_hz: 10
T_ref_C: 25
settle_s: 0
stations:
  - {id: x, mount: {X: up, Y: north}, table_rate_deg_s: 10, duration_s: 1}
  - {id: y, mount: {Y: up, Z: north}, table_rate_deg_s: 10, duration_s: 1}
  - {id: z, mount: {Z: up, X: north}, table_rate_deg_s: 10, duration_s: 1}
)");
  return plan;
}

struct LogOptions {
  std::vector<ColumnMapping> mapping;
  LogSyntax syntax;
};

// How the log is read, from the input's first byte (harness.h).
LogOptions OptionsOf(uint8_t pick, bool triad) {
  LogOptions o;
  const std::string map = triad ? "time_ms=t [ms],rate_x_deg_s=-Gx,rate_y_deg_s=Gy,rate_z_deg_s=Gz,temp_C=T"
                                : "time_ms=t [ms],table_rate_deg_s=-Table,rate_deg_s=Gyro,temp_C=T";
  if (pick & 2) o.mapping = ParseColumnMap(map);
  if ((pick & 4) && (pick & 2)) ApplyScales({triad ? "temp=10:mV/degC:0.5" : "rate=10:mV/(deg/s):2.5"}, &o.mapping);
  o.syntax = ParseLogSyntax(pick & 1 ? ";" : "auto", pick & 1 ? "," : ".", pick & 8 ? 1 : -1);
  return o;
}

// What a writer gave: its text, or its error.
struct TextOutcome {
  std::string text, error;
};

template <typename F>
TextOutcome RecordText(F&& f) {
  TextOutcome out;
  try {
    out.text = f();
  } catch (const Error& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace

void ReadRawLogBytes(const uint8_t* data, size_t size) {
  if (size == 0) return;
  const Plan& plan = SinglePlan();
  const std::string& p = WriteScratch(data + 1, size - 1);
  Expect([&] {
    const LogOptions o = OptionsOf(data[0], false);
    const ImportResult r = ImportLogs(plan, {p}, o.mapping, o.syntax);
    for (const ImportedStation& st : r.stations)
      if (st.log != 0 || st.begin < 0 || st.begin > st.end || st.end > static_cast<int64_t>(r.logs[0].blocks.size()))
        Fail("a station's blocks outside its log");
    // The canonical file read back in one piece and in pieces of a few
    // bytes on two threads: the same text or the same error.
    const auto canonical = [&](int64_t piece) {
      return RecordText([&] {
        std::string text;
        WriteCanonicalCsv(plan, r, "fuzz", [&](std::string_view s) { text += s; }, piece);
        return text;
      });
    };
    const TextOutcome whole = canonical(int64_t{1} << 40), pieces = canonical(37);
    if (whole.text != pieces.text || whole.error != pieces.error)
      Fail("the canonical CSV in one piece and in pieces disagree: '" + whole.error + "' against '" + pieces.error + "'");
    (void)ImportSummaryText(plan, r);
    (void)ImportSummaryMarkdown(plan, r);
    (void)ImportPlotSvg(plan, r);
  });
}

void ReadTriadLogBytes(const uint8_t* data, size_t size) {
  if (size == 0) return;
  const Plan& plan = TriadPlan();
  const std::string& p = WriteScratch(data + 1, size - 1);
  Expect([&] {
    const LogOptions o = OptionsOf(data[0], true);
    const TriadImportResult r = ImportTriadLog(plan, p, o.mapping, o.syntax);
    const size_t rows = r.rows_t_s.size();
    for (const auto& rate : r.rows_rate_deg_s)
      if (rate.size() != rows) Fail("a gyro's rows and the times differ in number");
    if (!r.rows_temp_C.empty() && r.rows_temp_C.size() != rows) Fail("the temperatures and the times differ in number");
    for (size_t k = 1; k < rows; ++k)
      if (!(r.rows_t_s[k] > r.rows_t_s[k - 1])) Fail("time not increasing in what was read");
    for (const TriadImportedStation& st : r.stations)
      if (st.begin < 0 || st.begin > st.end || st.end > static_cast<int64_t>(rows)) Fail("a station's rows outside the log");
    (void)TriadCanonicalCsv(plan, r, "fuzz");
    (void)TriadImportSummaryText(plan, r);
  });
}

void ReadImuLogBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] {
    const ImuSamples s = ReadImuSamples(p);
    for (int a = 0; a < 3; ++a)
      if (s.acc[a].size() != s.size() || s.rate[a].size() != s.size()) Fail("a column and the times differ in number");
    if (!s.station.empty() && s.station.size() != s.size()) Fail("the station column and the times differ in number");
    for (size_t k = 0; k < s.size(); ++k) {
      if (k > 0 && !(s.t_s[k] > s.t_s[k - 1])) Fail("time not increasing in what was read");
      for (int a = 0; a < 3; ++a)
        if (!std::isfinite(s.acc[a][k]) || !std::isfinite(s.rate[a][k])) Fail("a value read is not finite");
      if (!s.station.empty() && s.station[k] >= static_cast<int>(s.station_names.size())) Fail("a station index past the names");
    }
  });
}

namespace {

// A Kalibr file must be a YAML map of exactly the keys gyrocal writes.
void CheckKalibr(const std::string& yaml, bool triad) {
  std::set<std::string> keys;
  try {
    for (const auto& kv : YAML::Load(yaml)) keys.insert(kv.first.as<std::string>());
  } catch (const YAML::Exception& e) {
    Fail(std::string("the Kalibr export does not parse: ") + e.what());
  }
  for (const char* k : {"rostopic", "update_rate", "gyroscope_noise_density", "gyroscope_random_walk"})
    if (!keys.erase(k)) Fail(std::string("the Kalibr export lacks ") + k);
  for (const char* k : {"model", "gyroscopes", "accelerometer_noise_density"})
    if (triad) keys.erase(k);
  if (!keys.empty()) Fail("the Kalibr export has a key gyrocal does not write: " + *keys.begin());
}

// Every line of a MATLAB export is a comment or a piece of the one call.
void CheckMatlab(const std::string& m) {
  std::istringstream in(m);
  for (std::string line; std::getline(in, line);)
    if (line.empty() || (line[0] != '%' && line.rfind("params = gyroparams( ...", 0) != 0 && line.rfind("    '", 0) != 0))
      Fail("a MATLAB line outside the call and the comments: " + line.substr(0, 80));
}

void CheckJson(const std::string& json) {
  if (nlohmann::json::parse(json, nullptr, false).is_discarded()) Fail("the JSON export does not parse");
}

template <typename S, typename Export>
void ExportAll(const S& spec, const std::string& path, Export&& exporter, bool triad) {
  ExportOptions o;
  o.update_rate_hz = 100;
  const auto each = [&](ExportFormat f, auto&& check) {
    try {
      check(exporter(spec, path, f, o));
    } catch (const Error&) {
      // an undetermined value the target needs: refused by name
    }
  };
  each(ExportFormat::kKalibr, [&](const std::string& y) { CheckKalibr(y, triad); });
  each(ExportFormat::kMatlab, CheckMatlab);
  each(ExportFormat::kJson, CheckJson);
}

}  // namespace

void ExportSpecBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] {
    const Calibration c = ReadCalibration(p);
    if (c.sensor == Sensor::kSingle)
      ExportAll(c.gyro, p, ExportSpec, false);
    else
      ExportAll(c.triad, p, ExportTriadSpec, true);
    (void)SheetHtml(c, {});
  });
}

}  // namespace gyrocal::fuzz
