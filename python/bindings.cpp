// bindings.cpp: the gyrocal library in Python (module gyrocal._gyrocal; the
// package gyrocal wraps it). The same calls as the program's: the one Allan
// analysis, the campaign fit, plan check, acceptance, simulation and the
// spec files, their errors raised as gyrocal.Error with the same message.
// The GIL is released while the library computes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calib/accept.h"
#include "calib/error.h"
#include "calib/output_kind.h"
#include "calib/progress_hook.h"
#include "calib/simulate.h"
#include "calib/units.h"
#include "estimators/allan_analysis.h"
#include "estimators/campaign.h"
#include "estimators/fit.h"
#include "io/compensate_csv.h"
#include "io/csv.h"
#include "io/limits_io.h"
#include "io/observations_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/imu_io.h"
#include "io/triad_spec_io.h"
#include "calib/kinematics.h"
#include "calib/triad.h"
#include "estimators/imu_fit.h"
#include "estimators/imu_plan_check.h"
#include "estimators/triad_fit.h"
#include "report/noise_table.h"

namespace py = pybind11;

namespace gyrocal {
namespace {

// The hook of one call (calib/progress_hook.h): Python's pending signals are
// checked at each report, so Ctrl-C stops the work with KeyboardInterrupt;
// the user's callback, if any, hears of it at most ten times a second and
// at each stage's end. Installed while the GIL is held; the work calls it
// from this thread, which takes the GIL back for it.
ProgressHook PythonHook(py::object callback) {
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [callback = std::move(callback), last](const std::string& stage, double fraction) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (callback.is_none()) return;
    const auto now = std::chrono::steady_clock::now();
    if (fraction < 1 && now - *last < std::chrono::milliseconds(100)) return;
    *last = now;
    callback(stage, fraction);
  };
}

py::array_t<double> ToArray(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

TauSpacing SpacingOf(const std::string& taus) {
  if (taus == "octave") return TauSpacing::kOctave;
  if (taus == "decade") return TauSpacing::kDecade;
  if (taus == "all") return TauSpacing::kAll;
  throw Error("taus: '" + taus + "' is not octave, decade or all (give a list of seconds instead)");
}

// The Allan analysis of a rate series (the array is read, never written or
// copied: the analysis writes the phase to one buffer of its own, and a clip
// asked for works on that).
py::dict Allan(py::array_t<double, py::array::c_style | py::array::forcecast> rate, double sample_rate_hz,
               py::object taus, const std::string& unit, std::optional<double> clip_outliers,
               std::optional<double> tau_min_s, int threads, py::object progress) {
  if (!(sample_rate_hz > 0)) throw Error("sample_rate_hz must be positive");
  if (rate.ndim() != 1) throw Error("rate must be a 1-D array");
  AllanAnalysisOptions o;
  if (py::isinstance<py::str>(taus)) {
    o.spacing = SpacingOf(taus.cast<std::string>());
  } else {
    o.spacing = TauSpacing::kList;
    o.tau_list_s = taus.cast<std::vector<double>>();
  }
  o.unit = unit;
  o.rate_to_deg_h = unit == "deg_h"   ? 1.0
                    : unit == "deg_s" ? units::DegSToDegH(1.0)
                    : unit == "rad_s" ? units::RadSToDegH(1.0)
                                      : 0.0;
  if (o.rate_to_deg_h == 0) throw Error("unit: '" + unit + "' is not deg_h, deg_s or rad_s");
  o.clip_outliers_k = clip_outliers;
  o.fit.tau_min_s = tau_min_s;
  o.threads = threads;
  o.source = "array";
  const size_t n = static_cast<size_t>(rate.size());
  AllanAnalysis a;
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  {
    py::gil_scoped_release unlocked;
    a = AnalyseAllan(SeriesView(rate.data(), n), 1.0 / sample_rate_hz, o);
  }
  std::vector<double> tau, adev, lo, hi, edf, clusters;
  for (const AdevPoint& p : a.adev) {
    tau.push_back(p.tau_s);
    adev.push_back(p.adev);
    lo.push_back(p.adev_lo);
    hi.push_back(p.adev_hi);
    edf.push_back(p.edf);
    clusters.push_back(static_cast<double>(p.clusters));
  }
  py::dict out;
  out["tau_s"] = ToArray(tau);
  out["adev"] = ToArray(adev);
  out["adev_lo"] = ToArray(lo);
  out["adev_hi"] = ToArray(hi);
  out["edf"] = ToArray(edf);
  out["clusters"] = ToArray(clusters);
  out["spec_json"] = SpecToText(NoiseSpec(a, std::nullopt, "gyrocal.allan"), SpecFormat::kJson);
  out["check_table"] = NoiseModelCheckTable(a.check);
  out["missed"] = a.check.missed;
  out["chi2_per_dof"] = a.check.chi2_per_dof;
  out["notes"] = a.notes;
  out["warnings"] = a.warnings;
  out["outliers"] = a.outliers.count;
  return out;
}

std::string Json(const nlohmann::ordered_json& j) {
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

// A triad's campaign fit (sensor: triad), as `gyrocal fit` runs it.
py::dict FitTriad(const Plan& plan, const std::vector<std::string>& data_paths, const std::string& nominal_path,
                  CampaignInputs in) {
  std::optional<TriadSpec> nominal;
  if (!nominal_path.empty()) nominal = ReadTriadOrGyroSpec(nominal_path);
  std::array<const Spec*, kTriadAxes> axes{};
  for (int i = 0; i < kTriadAxes; ++i)
    if (nominal) axes[i] = &nominal->axes[i];
  in.nominal = nullptr;
  TriadCampaignFit fit;
  {
    py::gil_scoped_release unlocked;
    fit = FitTriadCampaign(in, axes, ReadTriadObservations(plan, data_paths, in.observation_options));
  }
  py::dict out;
  out["converged"] = fit.converged;
  if (!fit.converged) {
    const CampaignFit& f = fit.axes[fit.failed_axis];
    out["failed"] = std::string("gyro ") + kTriadAxisNames[fit.failed_axis] + ", " + f.failed_data_path +
                    ": the fit did not converge: " + f.solver_report;
    return out;
  }
  out["spec_json"] = Json(TriadSpecToJson(fit.spec));
  return out;
}

// An IMU session without a table (sensor: imu), as `gyrocal fit` runs it:
// the spec (a triad's, with `accelerometer` and `imu_session`) as JSON.
py::dict FitImu(const std::string& plan_path, const std::string& data_path, bool all_terms) {
  const ImuPlan plan = ReadImuPlan(plan_path);
  ImuFitOptions options;
  options.select_terms = !all_terms;
  ImuFit fit;
  {
    py::gil_scoped_release unlocked;
    fit = FitImuSession(plan, ReadImuSamples(data_path), options);
  }
  py::dict out;
  out["converged"] = true;
  out["spec_json"] = Json(ImuSpecToJson(fit, plan, ImuSpecInfo{plan_path, data_path, "", "gyrocal.fit (Python)", "", "", ""}));
  return out;
}

// The campaign fit of files, as `gyrocal fit` runs it; the spec as JSON
// text, the notes, and the converged flag.
py::dict Fit(const std::string& plan_path, const std::vector<std::string>& data_paths, const std::string& nominal_path,
             std::optional<double> clip_outliers, const std::vector<std::string>& exclude, bool all_terms,
             py::object progress) {
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  if (IsImuPlanFile(plan_path)) {
    if (data_paths.size() != 1) throw Error(plan_path, 0, "an IMU session is one log");
    return FitImu(plan_path, data_paths.front(), all_terms);
  }
  const Plan plan = ReadPlan(plan_path);
  std::optional<Spec> nominal;
  if (!nominal_path.empty()) nominal = ReadSpec(nominal_path);
  ObservationOptions obs;
  obs.clip_outliers_k = clip_outliers;
  obs.exclude = MergedExclusions(plan, exclude, "exclude");
  CampaignInputs in;
  in.plan = &plan;
  in.nominal = nominal ? &*nominal : nullptr;
  in.options.terms = plan.fit_terms;
  in.options.select_terms = !all_terms;
  in.observation_options = obs;
  in.provenance = Provenance{plan_path, nominal_path, "gyrocal.fit (Python)", "", ""};
  if (plan.sensor == Sensor::kTriad) return FitTriad(plan, data_paths, nominal_path, in);
  CampaignFit campaign;
  {
    py::gil_scoped_release unlocked;
    std::vector<Observations> runs;
    for (const std::string& d : data_paths) runs.push_back(ReadObservations(plan, d, obs));
    campaign = FitCampaign(in, std::move(runs));
  }
  py::dict out;
  out["converged"] = campaign.converged;
  if (!campaign.converged) {
    out["failed"] = campaign.failed_data_path + ": the fit did not converge: " + campaign.solver_report;
    return out;
  }
  out["spec_json"] = SpecToText(campaign.spec, SpecFormat::kJson);
  return out;
}

std::string ReadSpecJson(const std::string& path) {
  if (IsTriadSpecFile(path)) return Json(TriadSpecToJson(ReadTriadSpec(path)));
  return SpecToText(ReadSpec(path), SpecFormat::kJson);
}

void WriteSpecFile(const std::string& from_path, const std::string& to_path, const std::string& format) {
  const SpecFormat f = format == "json" ? SpecFormat::kJson : SpecFormat::kYaml;
  if (IsTriadSpecFile(from_path))
    WriteTriadSpec(ReadTriadSpec(from_path), to_path, f);
  else
    WriteSpec(ReadSpec(from_path), to_path, f);
}

py::list Accept(const std::string& spec_path, const std::string& limits_path) {
  const Limits limits = ReadLimits(limits_path);
  const Acceptance a =
      IsTriadSpecFile(spec_path) ? JudgeTriad(ReadTriadSpec(spec_path), limits) : Judge(ReadSpec(spec_path), limits);
  py::list rows;
  for (const LimitResult& r : a.results) {
    py::dict row;
    row["key"] = r.limit.key;
    row["limit"] = r.limit.text;
    row["determined"] = r.determined;
    row["value"] = r.value;
    row["sigma"] = r.sigma;
    row["upper_bound"] = r.upper_bound;
    row["margin"] = r.margin;
    row["probability_outside"] = r.probability_outside;
    row["verdict"] = VerdictName(r.verdict);
    row["basis"] = r.basis;
    rows.append(row);
  }
  py::dict overall;
  overall["key"] = "overall";
  overall["verdict"] = VerdictName(a.overall);
  rows.append(overall);
  return rows;
}

// One check's rows by key (a triad's gyro `axis` names them as its spec does).
py::dict PlanCheckRows(const PlanCheck& check, int axis) {
  py::dict out;
  for (size_t k = 0; k < kParams.size(); ++k) {
    if (check.off[k]) continue;
    py::dict p;
    p["fixed"] = check.fixed[k];
    p["sigma"] = check.sigma[k];
    p["sigma_all_terms"] = check.sigma_all_terms[k];
    if (!check.equipment.empty()) p["sigma_combined"] = check.sigma_combined[k];  // with the plan's equipment
    p["undetermined"] = !check.fixed[k] && !check.sigma_all_terms[k];
    out[(axis < 0 ? std::string(kParams[k].key) : TriadKey(axis, static_cast<int>(k))).c_str()] = p;
  }
  return out;
}

py::dict ExpectedSigmasOf(const ImuExpectedSigmas& e) {
  py::dict out;
  out["poses"] = e.poses;
  out["session_s"] = e.session_s;
  const auto axes = [](const std::array<double, 3>& v) {
    py::dict d;
    for (int i = 0; i < 3; ++i) d[kTriadAxisNames[i]] = v[i];
    return d;
  };
  out["acc_scale_ppm"] = axes(e.acc_scale_ppm);
  out["acc_bias_m_s2"] = axes(e.acc_bias_m_s2);
  out["acc_angle_mrad"] = axes(e.acc_angle_mrad);
  out["gyro_eps_K_ppm"] = axes(e.gyro_eps_K_ppm);
  out["gyro_ia_mrad"] = axes(e.gyro_ia_mrad);
  out["gyro_bias_deg_h"] = axes(e.gyro_bias_deg_h);
  out["gyro_g_deg_h_per_g"] = axes(e.gyro_g_deg_h_per_g);
  out["refused"] = e.refused;
  out["refused_why"] = e.refused_why;
  return out;
}

// An IMU session's plan (sensor: imu), as `gyrocal plan check` runs it:
// sessions of its shape simulated from the nominal and fitted.
py::dict ImuPlanCheckOf(const std::string& plan_path, const std::string& spec_path) {
  const ImuPlan plan = ReadImuPlan(plan_path);
  const TriadSpec gyros = ReadTriadOrGyroSpec(spec_path);
  ImuPlanCheck check;
  {
    py::gil_scoped_release unlocked;
    check = CheckImuPlan(plan, gyros);
  }
  py::dict out;
  out["at_plan"] = ExpectedSigmasOf(check.at_plan);
  py::list by_poses;
  for (const ImuExpectedSigmas& e : check.by_poses) by_poses.append(ExpectedSigmasOf(e));
  out["by_poses"] = by_poses;
  out["acc_noise_m_s2"] = check.acc_noise_m_s2;
  return out;
}

py::dict PlanCheckOf(const std::string& plan_path, const std::string& spec_path, py::object progress) {
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  if (IsImuPlanFile(plan_path)) return ImuPlanCheckOf(plan_path, spec_path);
  const Plan plan = ReadPlan(plan_path);
  const TermSettings terms = plan.fit_terms;
  if (plan.sensor == Sensor::kSingle) return PlanCheckRows(CheckPlan(plan, ReadSpec(spec_path), ObservationOptions{}, &terms), -1);
  const TriadSpec triad = ReadTriadOrGyroSpec(spec_path);
  py::dict out;
  for (int i = 0; i < kTriadAxes; ++i)
    out[kTriadAxisNames[i]] = PlanCheckRows(CheckPlan(GyroPlan(plan, i), triad.axes[i], ObservationOptions{}, &terms), i);
  return out;
}

py::dict SimulateTriadColumns(const std::string& spec_path, const Plan& plan, const SimulateOptions& o,
                              const std::string& output) {
  const TriadSpec spec = ReadTriadOrGyroSpec(spec_path);
  TriadRun run;
  {
    py::gil_scoped_release unlocked;
    run = SimulateTriad(spec, plan, o);
  }
  std::vector<double> t;
  std::vector<std::string> station;
  for (const Station& st : plan.stations)
    for (int64_t k = st.first_sample; k < st.first_sample + st.num_samples; ++k) {
      t.push_back(plan.SampleTime_s(k));
      station.push_back(st.id);
    }
  py::dict out;
  out["time_s"] = ToArray(t);
  out["station"] = py::cast(station);
  for (int i = 0; i < kTriadAxes; ++i) out[AxisColumn(output, kTriadAxisNames[i]).c_str()] = ToArray(run.output[i]);
  out["temp_C"] = ToArray(run.temp_C);
  return out;
}

py::dict Simulate(const std::string& spec_path, const std::string& plan_path, uint64_t seed, const std::string& output,
                  py::object progress) {
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  const Plan plan = ReadPlan(plan_path);
  SimulateOptions o;
  o.seed = seed;
  const std::optional<OutputKind> kind = OutputKindFromColumn(output);
  if (!kind) throw Error("output: '" + output + "' is not an output column (rate_deg_h, rate_deg_s, ...)");
  o.output = *kind;
  std::string why;
  if (!o.IsValid(plan, &why)) throw Error(why);
  if (plan.sensor == Sensor::kTriad) return SimulateTriadColumns(spec_path, plan, o, output);
  const Spec spec = ReadSpec(spec_path);
  std::vector<double> t, value, temp;
  std::vector<std::string> station;
  const int64_t total = plan.TotalSamples();
  int64_t done = 0;
  {
    py::gil_scoped_release unlocked;
    SimulateRun(spec, plan, o, [&](int64_t, size_t si, double t_s, double v, double temp_C) {
      if (++done % 65536 == 0) ReportProgress("simulate", static_cast<double>(done) / static_cast<double>(total));
      t.push_back(t_s);
      value.push_back(v);
      temp.push_back(temp_C);
      station.push_back(plan.stations[si].id);
    });
  }
  ReportProgress("simulate", 1.0);
  py::dict out;
  out["time_s"] = ToArray(t);
  out["station"] = py::cast(station);
  out[output.c_str()] = ToArray(value);
  out["temp_C"] = ToArray(temp);
  return out;
}

// Compensation of a data file into another, as `gyrocal compensate` does;
// plan_path (may be empty) gives the specific force by station.
int64_t Compensate(const std::string& spec_path, const std::string& data_path, const std::string& out_path,
                   const std::string& plan_path, py::object progress) {
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  if (IsImuSpecFile(spec_path)) {
    const ImuCalibration cal = *ReadImuCalibration(spec_path);
    py::gil_scoped_release unlocked;
    return CompensateImuCsv(cal, data_path, out_path);
  }
  std::optional<Plan> plan;
  if (!plan_path.empty()) plan = ReadPlan(plan_path);
  CompensateOptions options;
  if (plan) options.specific_force_g = PlanSpecificForce(*plan);
  if (IsTriadSpecFile(spec_path)) {
    const TriadSpec spec = ReadTriadSpec(spec_path);
    py::gil_scoped_release unlocked;
    return CompensateTriadCsv(spec, data_path, out_path, options, "gyrocal.compensate (Python)").rows;
  }
  const Spec spec = ReadSpec(spec_path);
  py::gil_scoped_release unlocked;
  return CompensateCsv(spec, data_path, out_path, options, "gyrocal.compensate (Python)").rows;
}

// Columns (numbers, or text such as the station) as the canonical CSV the
// program reads, each number in its shortest form that reads back to the
// same double (std::to_chars): a DataFrame's values reach the fit exactly,
// through the program's own reader.
void WriteColumnsCsv(const std::string& path, const std::vector<std::string>& names, const py::list& columns) {
  if (names.empty() || names.size() != columns.size()) throw Error("data: no columns, or names and columns differ");
  std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> numbers(names.size());
  std::vector<std::vector<std::string>> texts(names.size());
  std::vector<char> numeric(names.size(), 0);
  size_t rows = 0;
  for (size_t c = 0; c < names.size(); ++c) {
    const py::array column = py::array::ensure(columns[c]);
    numeric[c] = column && std::string("biuf").find(column.dtype().kind()) != std::string::npos;
    if (numeric[c])
      numbers[c] = columns[c].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    else
      texts[c] = columns[c].cast<std::vector<std::string>>();
    const size_t n = numeric[c] ? static_cast<size_t>(numbers[c].size()) : texts[c].size();
    if (c > 0 && n != rows) throw Error("data: column '" + names[c] + "' has " + std::to_string(n) + " rows, not " +
                                        std::to_string(rows));
    rows = n;
  }
  py::gil_scoped_release unlocked;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw Error(path, 0, "cannot write");
  std::string out;
  for (size_t c = 0; c < names.size(); ++c) out += (c ? "," : "") + names[c];
  out += '\n';
  char number[32];
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < names.size(); ++c) {
      if (c) out += ',';
      if (numeric[c]) {
        const auto end = std::to_chars(number, number + sizeof number, numbers[c].data()[r]).ptr;
        out.append(number, end);
      } else {
        out += texts[c][r];
      }
    }
    out += '\n';
    if (out.size() > (1 << 20)) {
      std::fwrite(out.data(), 1, out.size(), f);
      out.clear();
    }
  }
  const bool ok = std::fwrite(out.data(), 1, out.size(), f) == out.size();
  if (std::fclose(f) != 0 || !ok) throw Error(path, 0, "cannot write");
}

}  // namespace
}  // namespace gyrocal

PYBIND11_MODULE(_gyrocal, m) {
  using namespace gyrocal;
  m.doc() = "gyrocal: IEEE 952 gyro calibration (the compiled core; use the gyrocal package)";
  static py::exception<Error> error(m, "Error");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      error(e.what());
    }
  });
  m.def("allan", &Allan, py::arg("rate"), py::arg("sample_rate_hz"), py::arg("taus") = "octave",
        py::arg("unit") = "deg_h", py::arg("clip_outliers") = py::none(), py::arg("tau_min_s") = py::none(),
        py::arg("threads") = 2, py::arg("progress") = py::none());
  m.def("fit", &Fit, py::arg("plan_path"), py::arg("data_paths"), py::arg("nominal_path") = "",
        py::arg("clip_outliers") = py::none(), py::arg("exclude") = std::vector<std::string>{},
        py::arg("all_terms") = false, py::arg("progress") = py::none());
  m.def("read_spec_json", &ReadSpecJson, py::arg("path"));
  m.def("write_columns_csv", &WriteColumnsCsv, py::arg("path"), py::arg("names"), py::arg("columns"));
  m.def("write_spec_file", &WriteSpecFile, py::arg("from_path"), py::arg("to_path"), py::arg("format") = "yaml");
  m.def("accept", &Accept, py::arg("spec_path"), py::arg("limits_path"));
  m.def("plan_check", &PlanCheckOf, py::arg("plan_path"), py::arg("spec_path"), py::arg("progress") = py::none());
  m.def("compensate", &Compensate, py::arg("spec_path"), py::arg("data_path"), py::arg("out_path"),
        py::arg("plan_path") = "", py::arg("progress") = py::none());
  m.def("simulate", &Simulate, py::arg("spec_path"), py::arg("plan_path"), py::arg("seed") = 0,
        py::arg("output") = "rate_deg_h", py::arg("progress") = py::none());
}
