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
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calib/accept.h"
#include "calib/error.h"
#include "calib/output_kind.h"
#include "calib/params.h"
#include "calib/progress_hook.h"
#include "calib/simulate.h"
#include "calib/units.h"
#include "estimators/allan_analysis.h"
#include "estimators/campaign.h"
#include "estimators/fit.h"
#include "io/calibration_io.h"
#include "io/compensate_csv.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/finite_tree.h"
#include "io/limits_io.h"
#include "io/observations_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/imu_io.h"
#include "io/triad_spec_io.h"
#include "pipeline/fit_files.h"
#include "pipeline/plan_check_files.h"
#include "pipeline/plan_design_files.h"
#include "pipeline/simulate_files.h"
#include "calib/kinematics.h"
#include "calib/triad.h"
#include "estimators/imu_fit.h"
#include "estimators/imu_plan_check.h"
#include "estimators/plan_design.h"
#include "report/plan_design_report.h"
#include "estimators/triad_fit.h"
#include "report/imu_table.h"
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

// A JSON tree as the dicts, lists and numbers a Python user gets (null:
// None, a number the result does not have).
py::object ToPython(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = ToPython(it.value());
      return std::move(d);
    }
    case nlohmann::ordered_json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(ToPython(v));
      return std::move(l);
    }
    case nlohmann::ordered_json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::ordered_json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer: return py::int_(j.get<int64_t>());
    case nlohmann::ordered_json::value_t::number_unsigned: return py::int_(j.get<uint64_t>());
    case nlohmann::ordered_json::value_t::number_float: return py::float_(j.get<double>());
    default: return py::none();
  }
}

// Every result the module returns goes through here or RequireFiniteNumbers
// (io/finite_tree.h): no NaN or inf where a number is due reaches the user;
// `what` names the result in the error.
py::object CheckedResult(const nlohmann::ordered_json& tree, const std::string& what) {
  RequireFiniteNumbers(tree, what);
  return ToPython(tree);
}

nlohmann::ordered_json Optional(const std::optional<double>& x) {
  return x ? nlohmann::ordered_json(*x) : nlohmann::ordered_json();
}

TauSpacing SpacingOf(const std::string& taus) {
  if (taus == "octave") return TauSpacing::kOctave;
  if (taus == "decade") return TauSpacing::kDecade;
  if (taus == "all") return TauSpacing::kAll;
  throw Error("taus: '" + taus + "' is not octave, decade or all (give a list of seconds instead)");
}

// The options of an Allan call, every argument checked before any work:
// the library's own checks (AllanAnalysisOptions::IsValid) and those the
// program makes on its command line (a tau list of positive seconds).
AllanAnalysisOptions AllanOptionsOf(double sample_rate_hz, const py::object& taus, const std::string& unit,
                                    std::optional<double> clip_outliers, std::optional<double> tau_min_s,
                                    int threads) {
  // The ranges a plan's rate and a tau may take (calib/params.h): beyond
  // them the deviations are NaN (an interval of 1e300 s squared) or 0.
  const NumberRange& rates = InputRange("sample_rate_hz");
  const NumberRange& taus_s = InputRange("tau_s");
  if (!InRange(sample_rate_hz, rates) || !InRange(1.0 / sample_rate_hz, taus_s))
    throw Error("sample_rate_hz: " + MessageNumber(sample_rate_hz) + " Hz is outside " + RangeText(rates) +
                " or its interval outside " + RangeText(taus_s));
  AllanAnalysisOptions o;
  if (py::isinstance<py::str>(taus)) {
    o.spacing = SpacingOf(taus.cast<std::string>());
  } else {
    o.spacing = TauSpacing::kList;
    o.tau_list_s = taus.cast<std::vector<double>>();  // checked by IsValid, as the program's --taus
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
  o.source = "rate";
  std::string why;
  if (!o.IsValid(&why)) throw Error(why.rfind("--", 0) == 0 ? why.substr(2) : why);  // named as the argument
  return o;
}

py::dict AllanResultOf(const AllanAnalysis& a) {
  nlohmann::ordered_json table = {{"tau_s", {}}, {"adev", {}}, {"adev_lo", {}}, {"adev_hi", {}}, {"edf", {}},
                                  {"clusters", {}}};
  for (const AdevPoint& p : a.adev) {
    table["tau_s"].push_back(p.tau_s);
    table["adev"].push_back(p.adev);
    table["adev_lo"].push_back(p.adev_lo);
    table["adev_hi"].push_back(p.adev_hi);
    table["edf"].push_back(p.edf);
    table["clusters"].push_back(static_cast<double>(p.clusters));
  }
  RequireFiniteNumbers(table, "rate");
  const nlohmann::ordered_json spec = SpecToJson(NoiseSpec(a, std::nullopt, "gyrocal.allan"));
  RequireFiniteNumbers(spec["noise"], "rate: noise");
  py::dict out;
  for (auto it = table.begin(); it != table.end(); ++it) out[py::str(it.key())] = ToArray(it.value().get<std::vector<double>>());
  out["terms"] = ToPython(spec["noise"]);
  out["check_table"] = NoiseModelCheckTable(a.check);
  out["missed"] = a.check.missed;
  out["chi2_per_dof"] = a.check.chi2_per_dof;
  out["notes"] = a.notes;
  out["warnings"] = a.warnings;
  out["outliers"] = a.outliers.count;
  return out;
}

// The Allan analysis of a rate series (the array is read, never written or
// copied: the analysis writes the phase to one buffer of its own, and a clip
// asked for works on that).
py::dict Allan(py::array_t<double, py::array::c_style | py::array::forcecast> rate, double sample_rate_hz,
               py::object taus, const std::string& unit, std::optional<double> clip_outliers,
               std::optional<double> tau_min_s, int threads, py::object progress) {
  if (rate.ndim() != 1) throw Error("rate: a 1-D array is needed, not " + std::to_string(rate.ndim()) + "-D");
  const AllanAnalysisOptions o = AllanOptionsOf(sample_rate_hz, taus, unit, clip_outliers, tau_min_s, threads);
  const size_t n = static_cast<size_t>(rate.size());
  AllanAnalysis a;
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  {
    py::gil_scoped_release unlocked;
    a = AnalyseAllan(SeriesView(rate.data(), n), 1.0 / sample_rate_hz, o);
  }
  return AllanResultOf(a);
}

// The campaign fit of files, as `gyrocal fit` runs it (pipeline/fit_files.h
// FitFiles, which reads, checks and dispatches on the sensor kind): the
// spec as a dict (a triad's; an IMU session's with `accelerometer` and
// `imu_session`), and the converged flag (or the reason it failed).
py::dict Fit(const std::string& plan_path, const std::vector<std::string>& data_paths, const std::string& nominal_path,
             std::optional<double> clip_outliers, const std::vector<std::string>& exclude, bool all_terms,
             py::object progress) {
  FitRequest request;
  request.plan_path = plan_path, request.data_paths = data_paths, request.nominal_path = nominal_path;
  request.option_prefix = "";  // messages name the arguments: data, exclude
  request.select_terms = !all_terms, request.clip_outliers_k = clip_outliers, request.exclude = exclude;
  request.provenance = Provenance{plan_path, nominal_path, "gyrocal.fit (Python)", "", "", ""};
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  FitOutcome fit;
  {
    py::gil_scoped_release unlocked;
    fit = FitFiles(request);
  }
  py::dict out;
  out["converged"] = fit.converged;
  if (!fit.converged) {
    out["failed"] = fit.failed_where + ": the fit did not converge: " + fit.solver_report;
    return out;
  }
  if (fit.kind == FitKind::kImu)
    out["spec"] = CheckedResult(ImuSpecToJson(fit.imu, fit.imu_plan,
                                              ImuSpecInfo{plan_path, fit.imu_data_path, "", "gyrocal.fit (Python)", "",
                                                          "", ""}),
                                fit.imu_data_path);
  else if (fit.kind == FitKind::kTriad)
    out["spec"] = CheckedResult(TriadSpecToJson(fit.triad.spec), data_paths.front());
  else
    out["spec"] = CheckedResult(SpecToJson(fit.campaign.spec), data_paths.front());
  return out;
}

py::object ReadSpecDict(const std::string& path) { return CheckedResult(CalibrationToJson(ReadCalibration(path)), path); }

// A spec read back as gyrocal reads it, then written atomically; never over
// the file it was read from.
void WriteSpecFile(const std::string& from_path, const std::string& to_path, const std::string& format) {
  if (format != "yaml" && format != "json") throw Error("format: '" + format + "' is not yaml or json");
  RefuseOutputsThatAreInputs({{"path", to_path}}, {{"spec", from_path}});
  const SpecFormat f = format == "json" ? SpecFormat::kJson : SpecFormat::kYaml;
  WriteCalibration(ReadCalibration(from_path), to_path, f);
}

py::object Accept(const std::string& spec_path, const std::string& limits_path) {
  const Limits limits = ReadLimits(limits_path);
  const Acceptance a = Judge(ReadCalibration(spec_path), limits);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const LimitResult& r : a.results)
    rows.push_back({{"key", r.limit.key},
                    {"limit", r.limit.text},
                    {"determined", r.determined},
                    {"value", r.value},
                    {"sigma", Optional(r.sigma)},
                    {"upper_bound", Optional(r.upper_bound)},
                    {"margin", r.margin},
                    {"probability_outside", Optional(r.probability_outside)},
                    {"verdict", VerdictName(r.verdict)},
                    {"basis", r.basis}});
  nlohmann::ordered_json overall = {{"key", "overall"}, {"verdict", VerdictName(a.overall)}};
  const std::string& why = a.overall_reason.empty() ? a.overall_note : a.overall_reason;
  if (!why.empty()) overall["basis"] = why;  // the CLI's overall line's reason
  rows.push_back(overall);
  return CheckedResult(rows, spec_path);
}

// One check's rows by key (a triad's gyro `axis` names them as its spec does).
nlohmann::ordered_json PlanCheckRows(const PlanCheck& check, int axis) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (size_t k = 0; k < kParams.size(); ++k) {
    if (check.off[k]) continue;
    nlohmann::ordered_json p = {{"fixed", check.fixed[k]},
                                {"sigma", Optional(check.sigma[k])},
                                {"sigma_all_terms", Optional(check.sigma_all_terms[k])}};
    if (!check.equipment.empty()) p["sigma_combined"] = Optional(check.sigma_combined[k]);  // with the plan's equipment
    p["undetermined"] = !check.fixed[k] && !check.sigma_all_terms[k];
    out[ParamKeys{axis}.KeyOf(static_cast<int>(k))] = p;
  }
  return out;
}

// As `gyrocal plan check` runs it (pipeline/plan_check_files.h), with the
// plan's term settings.
py::object PlanCheckOf(const std::string& plan_path, const std::string& spec_path, py::object progress) {
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  PlanCheckRequest request;
  request.plan_path = plan_path, request.spec_path = spec_path, request.option_prefix = "";
  PlanCheckOutcome check;
  {
    py::gil_scoped_release unlocked;
    check = CheckPlanFiles(request);
  }
  if (check.sensor == Sensor::kImu) return CheckedResult(ImuPlanCheckJson(check.imu), plan_path);
  if (check.sensor == Sensor::kSingle) return CheckedResult(PlanCheckRows(check.gyros[0], -1), plan_path);
  nlohmann::ordered_json out;
  for (int i = 0; i < kTriadAxes; ++i) out[kTriadAxisNames[i]] = PlanCheckRows(check.gyros[i], i);
  return CheckedResult(out, plan_path);
}

// gyrocal plan design in memory: the plan's YAML text (commented, as --out
// writes it), the report as --format json gives it, and as Markdown.
py::dict PlanDesignOf(const std::string& spec_path, const std::string& limits_path, double budget_h,
                      const std::string& equipment_path, const std::string& base_path, double sample_rate_hz,
                      double max_h, double bin_s) {
  PlanDesignRequest request;
  request.spec_path = spec_path;
  request.limits_path = limits_path;
  request.equipment_path = equipment_path;
  request.base_path = base_path;
  request.inputs.budget_s = budget_h * 3600;
  request.inputs.max_s = max_h * 3600;
  request.inputs.sample_rate_hz = sample_rate_hz;
  request.inputs.observations.bin_s = bin_s;
  PlanDesignOutcome outcome;
  {
    py::gil_scoped_release unlocked;
    outcome = DesignPlanFiles(request);
  }
  const PlanDesign& design = outcome.design;
  const Limits& limits = outcome.limits;
  const DesignInputs& in = request.inputs;
  py::dict out;
  out["plan_yaml"] = CommentedPlanYaml(design);
  out["report"] = CheckedResult(nlohmann::ordered_json::parse(PlanDesignJson(design, limits, in.budget_s)), spec_path);
  out["markdown"] = PlanDesignMarkdown(design, limits, in.budget_s);
  return out;
}

// A simulated column: a spec or plan no file would hold can still overflow
// (the spec dict's numbers are the reader's to range-check).
py::array_t<double> SimulatedColumn(const std::vector<double>& v, const std::string& name) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw Error("simulate: sample " + std::to_string(i) + " of " + name + " is " + MessageNumber(v[i]) +
                  ": the spec and plan give no finite output there");
  return ToArray(v);
}

// As `gyrocal simulate` runs it (pipeline/simulate_files.h), one log of the
// plan: station's alone, or (empty) the main log's.
py::dict Simulate(const std::string& spec_path, const std::string& plan_path, uint64_t seed, const std::string& output,
                  py::object progress, const std::string& station) {
  const std::optional<OutputKind> kind = OutputKindFromColumn(output);
  if (!kind) throw Error("output: '" + output + "' is not an output column (rate_deg_h, rate_deg_s, ...)");
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  SimulateRequest request;
  request.spec_path = spec_path, request.plan_path = plan_path, request.station = station;
  request.options.seed = seed;
  request.options.output = *kind;
  Simulation sim;
  std::vector<double> t, temp, chamber;
  std::array<std::vector<double>, kTriadAxes> value;
  std::vector<std::string> station_of;
  {
    py::gil_scoped_release unlocked;
    sim = ReadSimulation(request);
    RunSimulation(sim, [&](const SimulatedSample& s) {
      t.push_back(s.t_s);
      for (int i = 0; i < sim.gyros; ++i) value[i].push_back(s.output[i]);
      temp.push_back(s.temp_C);
      if (sim.chamber) chamber.push_back(s.chamber_C);
      station_of.push_back(sim.plan.stations[s.station].id);
    });
  }
  py::dict out;
  out["time_s"] = ToArray(t);
  out["station"] = py::cast(station_of);
  for (int i = 0; i < sim.gyros; ++i) {
    const std::string column = sim.gyros == 1 ? output : AxisColumn(output, kTriadAxisNames[i]);
    out[column.c_str()] = SimulatedColumn(value[i], column);
  }
  out["temp_C"] = ToArray(temp);
  // The plan's temperature.log_chamber: the chamber's beside the gyro's, as
  // `gyrocal simulate` writes it (the fit measures the lag from the two).
  if (sim.chamber) out["temp_chamber_C"] = ToArray(chamber);
  out["notes"] = sim.notes;  // what `gyrocal simulate` prints as notes
  return out;
}

// Compensation of a data file into another, as `gyrocal compensate` does;
// plan_path (may be empty) gives the specific force by station.
int64_t Compensate(const std::string& spec_path, const std::string& data_path, const std::string& out_path,
                   const std::string& plan_path, py::object progress) {
  const ProgressHookScope hook(PythonHook(std::move(progress)));
  const Calibration spec = ReadCalibration(spec_path);
  const std::optional<Plan> plan = ReadCompensationPlan(spec, plan_path, kDefaultMaxSamples);
  py::gil_scoped_release unlocked;
  return CompensateCalibrationCsv(spec, data_path, out_path, plan ? &*plan : nullptr, CompensateOptions{},
                                  "gyrocal.compensate (Python)")
      .rows;
}

// Text the reader splits on (it reads no quotes: io/csv.h) cannot be
// written: a comma, quote or line break in a station id would add fields or
// rows. Refused by its column and line (the caller names the user's row).
bool SafeCsvText(const std::string& text) { return text.find_first_of(",\"\r\n") == std::string::npos; }

// Columns as the writer takes them: numbers (read in place when float64) or
// text, every column as long as the first, no text the reader would split.
struct CsvColumns {
  std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> numbers;
  std::vector<std::vector<std::string>> texts;
  std::vector<char> numeric;
  size_t rows = 0;
};

CsvColumns ColumnsOf(const std::string& path, const std::vector<std::string>& names, const py::list& columns) {
  if (names.empty() || names.size() != columns.size()) throw Error(path, 0, "no columns, or names and columns differ");
  CsvColumns out;
  out.numbers.resize(names.size());
  out.texts.resize(names.size());
  out.numeric.assign(names.size(), 0);
  for (size_t c = 0; c < names.size(); ++c) {
    if (names[c].empty() || !SafeCsvText(names[c]) || names[c][0] == '#')
      throw Error(path, 0, "column " + QuotedField(names[c]) +
                               ": a column name must be non-empty, not start with '#', and hold no comma, quote or "
                               "line break");
    const py::array column = py::array::ensure(columns[c]);
    out.numeric[c] = column && std::string("biuf").find(column.dtype().kind()) != std::string::npos;
    if (out.numeric[c])
      out.numbers[c] = columns[c].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    else
      out.texts[c] = columns[c].cast<std::vector<std::string>>();
    const size_t n = out.numeric[c] ? static_cast<size_t>(out.numbers[c].size()) : out.texts[c].size();
    if (c > 0 && n != out.rows)
      throw Error(path, 0, "column '" + names[c] + "' has " + std::to_string(n) + " rows, not " + std::to_string(out.rows));
    out.rows = n;
  }
  for (size_t c = 0; c < names.size(); ++c)
    for (size_t r = 0; !out.numeric[c] && r < out.rows; ++r) {
      const std::string& t = out.texts[c][r];
      // The first field of a row: the reader skips a line that is blank or
      // starts with '#', so the row would vanish.
      if (!SafeCsvText(t) || (c == 0 && (t.empty() || t[0] == '#')))
        throw Error(path, static_cast<int>(std::min<size_t>(r + 2, INT32_MAX)),
                    "column '" + names[c] + "': " + QuotedField(t) +
                        (c == 0 ? " cannot be written: a first column's text must be non-empty, not start with '#', "
                                  "and hold no comma, quote or line break"
                                : " cannot be written: text must hold no comma, quote or line break"));
    }
  return out;
}

// Columns (numbers, or text such as the station) as the canonical CSV the
// program reads, each number in its shortest form that reads back to the
// same double (std::to_chars): a DataFrame's values reach the fit exactly,
// through the program's own reader (a NaN is written as nan, which it
// refuses by line, the caller naming the user's row).
void WriteColumnsCsv(const std::string& path, const std::vector<std::string>& names, const py::list& columns) {
  const CsvColumns cols = ColumnsOf(path, names, columns);
  py::gil_scoped_release unlocked;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw Error(path, 0, "cannot write");
  std::string out;
  for (size_t c = 0; c < names.size(); ++c) out += (c ? "," : "") + names[c];
  out += '\n';
  char number[32];
  bool ok = true;
  for (size_t r = 0; r < cols.rows; ++r) {
    for (size_t c = 0; c < names.size(); ++c) {
      if (c) out += ',';
      if (cols.numeric[c]) {
        const auto end = std::to_chars(number, number + sizeof number, cols.numbers[c].data()[r]).ptr;
        out.append(number, end);
      } else {
        out += cols.texts[c][r];
      }
    }
    out += '\n';
    if (out.size() > (1 << 20)) {
      ok = ok && std::fwrite(out.data(), 1, out.size(), f) == out.size();
      out.clear();
    }
  }
  ok = ok && std::fwrite(out.data(), 1, out.size(), f) == out.size();
  if (std::fclose(f) != 0 || !ok) throw Error(path, 0, "cannot write");
}

}  // namespace
}  // namespace gyrocal

PYBIND11_MODULE(_gyrocal, m) {
  using namespace gyrocal;
  m.doc() = "gyrocal: IEEE 952 gyro calibration (the compiled core; use the gyrocal package)";
  // gyrocal.Error is a ValueError (bad input), with the library's file,
  // line and problem; row and column name a DataFrame's (set by the package).
  static py::exception<Error> error(m, "Error", PyExc_ValueError);
  error.attr("file") = "";
  error.attr("line") = 0;
  error.attr("problem") = "";
  error.attr("row") = py::none();
  error.attr("column") = py::none();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      const std::string what = e.what();  // the problem capped as Error caps it, after "file:line: "
      const size_t prefix = e.file().empty() ? 0 : e.file().size() + (e.line() > 0 ? std::to_string(e.line()).size() + 1 : 0) + 2;
      py::object instance = py::handle(error.ptr())(what);  // an instance, to carry the attributes
      instance.attr("file") = e.file();
      instance.attr("line") = e.line();
      instance.attr("problem") = what.substr(std::min(prefix, what.size()));
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });
  m.def("allan", &Allan, py::arg("rate"), py::arg("sample_rate_hz"), py::arg("taus") = "octave",
        py::arg("unit") = "deg_h", py::arg("clip_outliers") = py::none(), py::arg("tau_min_s") = py::none(),
        py::arg("threads") = 2, py::arg("progress") = py::none());
  m.def("fit", &Fit, py::arg("plan_path"), py::arg("data_paths"), py::arg("nominal_path") = "",
        py::arg("clip_outliers") = py::none(), py::arg("exclude") = std::vector<std::string>{},
        py::arg("all_terms") = false, py::arg("progress") = py::none());
  m.def("read_spec", &ReadSpecDict, py::arg("path"));
  m.def("write_columns_csv", &WriteColumnsCsv, py::arg("path"), py::arg("names"), py::arg("columns"));
  m.def("write_spec_file", &WriteSpecFile, py::arg("from_path"), py::arg("to_path"), py::arg("format") = "yaml");
  m.def("accept", &Accept, py::arg("spec_path"), py::arg("limits_path"));
  m.def("plan_design", &PlanDesignOf, py::arg("spec_path"), py::arg("limits_path"), py::arg("budget_h"),
        py::arg("equipment_path"), py::arg("base_path"), py::arg("sample_rate_hz"), py::arg("max_h"), py::arg("bin_s"));
  m.def("plan_check", &PlanCheckOf, py::arg("plan_path"), py::arg("spec_path"), py::arg("progress") = py::none());
  m.def("compensate", &Compensate, py::arg("spec_path"), py::arg("data_path"), py::arg("out_path"),
        py::arg("plan_path") = "", py::arg("progress") = py::none());
  m.def("simulate", &Simulate, py::arg("spec_path"), py::arg("plan_path"), py::arg("seed") = 0,
        py::arg("output") = "rate_deg_h", py::arg("progress") = py::none(), py::arg("station") = "");
}
