#include "io/spec_sections_json.h"

namespace gyrocal {

namespace {

using J = nlohmann::ordered_json;

// A key's value as T, or fallback when the key is absent.
template <typename T>
T Get(const J& j, const char* key, T fallback) {
  const auto it = j.find(key);
  return it == j.end() || it->is_null() ? fallback : it->template get<T>();
}
// Text, also where a hand-written file left a number unquoted.
template <>
std::string Get<std::string>(const J& j, const char* key, std::string fallback) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return fallback;
  return it->is_string() ? it->get<std::string>() : it->dump();
}
int GetInt(const J& j, const char* key) { return static_cast<int>(Get<double>(j, key, 0.0)); }
std::optional<double> GetOptional(const J& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  return it->get<double>();
}

J SpansToJson(const std::vector<std::array<double, 2>>& spans) {
  J a = J::array();
  for (const auto& sp : spans) a.push_back(J::array({sp[0], sp[1]}));
  return a;
}

std::vector<std::array<double, 2>> SpansFromJson(const J& j, const char* key) {
  std::vector<std::array<double, 2>> out;
  if (j.contains(key))
    for (const auto& sp : j[key]) out.push_back({sp.at(0).get<double>(), sp.at(1).get<double>()});
  return out;
}

// A station's faults, only the keys that have something to say.
void FaultsToJson(const StationFaults& f, J* j) {
  if (f.outliers > 0)
    (*j)["outliers"] = J{{"count", f.outliers},
                         {"k_sigma", f.outlier_k},
                         {"clipped", f.clipped},
                         {"first_t_s", f.outlier_times_s},
                         {"largest_sigmas", f.largest_outlier_sigmas}};
  if (!f.gaps_s.empty()) (*j)["gaps_s"] = SpansToJson(f.gaps_s);
  if (!f.excluded_s.empty()) (*j)["excluded_s"] = SpansToJson(f.excluded_s);
  if (!f.frozen_s.empty()) (*j)["frozen_s"] = SpansToJson(f.frozen_s);
  if (f.excluded) (*j)["excluded"] = true;
}

StationFaults FaultsFromJson(const J& j) {
  StationFaults f;
  if (j.contains("outliers")) {
    const J& o = j["outliers"];
    f.outliers = static_cast<int64_t>(Get(o, "count", 0.0));
    f.outlier_k = Get(o, "k_sigma", 0.0);
    f.clipped = static_cast<int64_t>(Get(o, "clipped", 0.0));
    if (o.contains("first_t_s")) f.outlier_times_s = o["first_t_s"].get<std::vector<double>>();
    f.largest_outlier_sigmas = Get(o, "largest_sigmas", 0.0);
  }
  f.gaps_s = SpansFromJson(j, "gaps_s");
  f.excluded_s = SpansFromJson(j, "excluded_s");
  f.frozen_s = SpansFromJson(j, "frozen_s");
  f.excluded = Get(j, "excluded", false);
  return f;
}

J StationToJson(const StationFitRow& s) {
  J j{{"id", s.id},
           {"bins", s.bins},
           {"residual_deg_h", s.residual_deg_h},
           {"normalized", s.normalized},
           {"table_rate_deg_s", s.table_rate_deg_s},
           {"temp_C", s.temp_C},
           {"reference_rate_deg_h", s.reference_rate_deg_h},
           {"model_bias_deg_h", s.model_bias_deg_h},
           {"rate_table", s.rate_table}};
  if (s.temp_span_C) j["temp_span_C"] = J::array({(*s.temp_span_C)[0], (*s.temp_span_C)[1]});
  if (s.temp_rate_C_per_min != 0.0) j["temp_rate_C_per_min"] = s.temp_rate_C_per_min;
  if (!s.temp_segments.empty()) {
    J segs = J::array();
    for (const auto& g : s.temp_segments)
      segs.push_back(J{{"bins", g.bins},
                       {"temp_C", g.temp_C},
                       {"temp_rate_C_per_min", g.temp_rate_C_per_min},
                       {"residual_deg_h", g.residual_deg_h},
                       {"sigma_deg_h", g.sigma_deg_h}});
    j["temp_segments"] = segs;
  }
  if (s.missing_samples > 0) j["missing_samples"] = s.missing_samples;
  FaultsToJson(s.faults, &j);
  return j;
}

StationFitRow StationFromJson(const J& j) {
  StationFitRow s;
  s.id = Get<std::string>(j, "id", "");
  s.bins = GetInt(j, "bins");
  s.residual_deg_h = Get(j, "residual_deg_h", 0.0);
  s.normalized = Get(j, "normalized", 0.0);
  s.table_rate_deg_s = Get(j, "table_rate_deg_s", 0.0);
  s.temp_C = Get(j, "temp_C", 0.0);
  s.reference_rate_deg_h = Get(j, "reference_rate_deg_h", 0.0);
  s.model_bias_deg_h = Get(j, "model_bias_deg_h", 0.0);
  s.rate_table = Get(j, "rate_table", false);
  if (j.contains("temp_span_C")) {
    const auto span = j["temp_span_C"].get<std::vector<double>>();
    if (span.size() == 2) s.temp_span_C = std::array<double, 2>{span[0], span[1]};
  }
  s.temp_rate_C_per_min = Get(j, "temp_rate_C_per_min", 0.0);
  if (j.contains("temp_segments"))
    for (const J& g : j["temp_segments"]) {
      StationFitRow::TempSegment seg;
      seg.bins = GetInt(g, "bins");
      seg.temp_C = Get(g, "temp_C", 0.0);
      seg.temp_rate_C_per_min = Get(g, "temp_rate_C_per_min", 0.0);
      seg.residual_deg_h = Get(g, "residual_deg_h", 0.0);
      seg.sigma_deg_h = Get(g, "sigma_deg_h", 0.0);
      s.temp_segments.push_back(seg);
    }
  s.missing_samples = static_cast<int64_t>(Get(j, "missing_samples", 0.0));
  s.faults = FaultsFromJson(j);
  return s;
}

J RunToJson(const RunFitSummary& f) {
  J j = J::object();
  j["residuals"] = f.residuals;
  j["parameters_estimated"] = f.parameters_estimated;
  j["chi2"] = f.chi2;
  j["dof"] = f.dof;
  if (f.Chi2PerDof()) j["chi2_per_dof"] = *f.Chi2PerDof();
  j["residual_rms_whitened"] = f.residual_rms_whitened;
  j["sigma_scale"] = f.sigma_scale;
  j["noise_model"] = f.noise_model;
  j["loss"] = f.loss;
  if (f.loss_scale_sigma) j["loss_scale_sigma"] = *f.loss_scale_sigma;
  j["solver"] = f.solver;
  J stations = J::array();
  for (const auto& s : f.stations) stations.push_back(StationToJson(s));
  j["stations"] = stations;
  if (f.downweighted_stations) j["downweighted_stations"] = *f.downweighted_stations;
  if (!f.data.empty()) j["data"] = f.data;
  if (f.parameters) {
    J p = J::object();
    for (size_t k = 0; k < kParams.size(); ++k)
      if (!TermAbsent(static_cast<int>(k), (*f.parameters)[k])) p[kParams[k].key] = EstimateToJson((*f.parameters)[k]);
    j["parameters"] = p;
  }
  return j;
}

Estimate EstimateFromJson(const J& j) {
  Estimate e;
  e.undetermined = Get(j, "undetermined", false);
  e.not_significant = Get(j, "not_significant", false);
  e.fixed = Get(j, "fixed", false);
  e.value = e.undetermined || e.not_significant ? Get(j, "held_at", 0.0) : Get(j, "value", 0.0);
  if (e.not_significant) {
    e.tested_value = Get(j, "value", 0.0);
    e.tested_sigma = Get(j, "sigma", 0.0);
    e.bound_95 = Get(j, "bound_95", 0.0);
  } else {
    e.sigma = GetOptional(j, "sigma");
  }
  e.upper_bound = GetOptional(j, "upper_bound");
  e.upper_bound_k2 = GetOptional(j, "upper_bound_k2");
  if (e.undetermined) e.held_from = Get<std::string>(j, "held_from", "");
  e.note = Get<std::string>(j, "note", "");
  return e;
}

RunFitSummary RunFromJson(const J& j) {
  RunFitSummary f;
  f.residuals = GetInt(j, "residuals");
  f.parameters_estimated = GetInt(j, "parameters_estimated");
  f.chi2 = Get(j, "chi2", 0.0);
  f.dof = GetInt(j, "dof");
  f.residual_rms_whitened = Get(j, "residual_rms_whitened", 0.0);
  f.sigma_scale = Get(j, "sigma_scale", 1.0);
  f.noise_model = Get<std::string>(j, "noise_model", "");
  f.loss = Get<std::string>(j, "loss", "");
  f.loss_scale_sigma = GetOptional(j, "loss_scale_sigma");
  f.solver = Get<std::string>(j, "solver", "");
  if (j.contains("stations"))
    for (const auto& s : j["stations"]) f.stations.push_back(StationFromJson(s));
  if (j.contains("downweighted_stations"))
    f.downweighted_stations = j["downweighted_stations"].get<std::vector<std::string>>();
  f.data = Get<std::string>(j, "data", "");
  if (j.contains("parameters")) {
    std::array<Estimate, kParams.size()> p{};
    for (size_t k = 0; k < kParams.size(); ++k)
      if (j["parameters"].contains(kParams[k].key)) p[k] = EstimateFromJson(j["parameters"][kParams[k].key]);
    f.parameters = p;
  }
  return f;
}

J FigureToJson(const Ieee952Figure& f) {
  if (f.undetermined) return J{{"undetermined", true}, {"why", f.why}};
  J j = J::object();
  j["value"] = f.value;
  if (f.sigma) j["sigma"] = *f.sigma;
  if (f.noise_floor) {
    j["noise_floor"] = *f.noise_floor;
    j["within_noise"] = f.WithinNoise();
  }
  if (!f.unit.empty()) j["unit"] = f.unit;
  if (!f.note.empty()) j["note"] = f.note;
  return j;
}

Ieee952Figure FigureFromJson(const J& j) {
  Ieee952Figure f;
  f.undetermined = Get(j, "undetermined", false);
  f.why = Get<std::string>(j, "why", "");
  f.value = Get(j, "value", 0.0);
  f.sigma = GetOptional(j, "sigma");
  f.noise_floor = GetOptional(j, "noise_floor");
  f.unit = Get<std::string>(j, "unit", "");
  f.note = Get<std::string>(j, "note", "");
  return f;
}

}  // namespace

J EstimateToJson(const Estimate& e) {
  J v = J::object();
  if (e.undetermined) {  // no number is written for it, only where it was held
    v["undetermined"] = true;
    if (e.value != 0.0) v["held_at"] = e.value;
    if (e.value != 0.0 && !e.held_from.empty()) v["held_from"] = e.held_from;  // not measured
    if (e.upper_bound) v["upper_bound"] = *e.upper_bound;
    if (e.upper_bound && e.upper_bound_k2) v["upper_bound_k2"] = *e.upper_bound_k2;
    if (!e.note.empty()) v["note"] = e.note;
    return v;
  }
  if (e.not_significant) {  // held at held_at; the numbers are the test's
    v["not_significant"] = true;
    v["value"] = e.tested_value;
    v["sigma"] = e.tested_sigma;
    v["bound_95"] = e.bound_95;
    v["held_at"] = e.value;
    if (!e.note.empty()) v["note"] = e.note;
    return v;
  }
  v["value"] = e.value;
  if (e.fixed) v["fixed"] = true;
  if (e.sigma) v["sigma"] = *e.sigma;
  if (e.tau_range_s) v["tau_range_s"] = J::array({(*e.tau_range_s)[0], (*e.tau_range_s)[1]});
  if (!e.note.empty()) v["note"] = e.note;
  return v;
}

J FitSectionToJson(const FitSection& fit) {
  if (fit.runs <= 1 && fit.per_run.size() == 1) {
    J j = RunToJson(fit.per_run.front());
    j["noise_section"] = fit.noise_section;
    if (!fit.term_selection.empty()) j["term_selection"] = fit.term_selection;
    if (!fit.notes.empty()) j["notes"] = fit.notes;
    return j;
  }
  J j = J::object();
  j["runs"] = fit.runs;
  J per_run = J::array();
  for (const auto& r : fit.per_run) per_run.push_back(RunToJson(r));
  j["per_run"] = per_run;
  J rep = J::object();
  if (fit.bias_repeatability_deg_h) rep["bias_deg_h"] = *fit.bias_repeatability_deg_h;
  if (fit.eps_K_repeatability_ppm) rep["eps_K_ppm"] = *fit.eps_K_repeatability_ppm;
  rep["note"] = "standard deviation of the runs' estimates";
  j["repeatability"] = rep;
  j["noise_section"] = fit.noise_section;
  j["combination"] = fit.combination;
  if (!fit.term_selection.empty()) j["term_selection"] = fit.term_selection;
  if (!fit.notes.empty()) j["notes"] = fit.notes;
  return j;
}

FitSection FitSectionFromJson(const J& j) {
  FitSection fit;
  fit.noise_section = Get<std::string>(j, "noise_section", "");
  fit.term_selection = Get<std::string>(j, "term_selection", "");
  if (j.contains("notes")) fit.notes = j["notes"].get<std::vector<std::string>>();
  if (!j.contains("per_run")) {
    fit.per_run.push_back(RunFromJson(j));
    return fit;
  }
  fit.runs = GetInt(j, "runs");
  for (const auto& r : j["per_run"]) fit.per_run.push_back(RunFromJson(r));
  if (j.contains("repeatability")) {
    fit.bias_repeatability_deg_h = GetOptional(j["repeatability"], "bias_deg_h");
    fit.eps_K_repeatability_ppm = GetOptional(j["repeatability"], "eps_K_ppm");
  }
  fit.combination = Get<std::string>(j, "combination", "");
  return fit;
}

J CovarianceToJson(const CovarianceSection& cov) {
  J matrix = J::array();
  for (int a = 0; a < cov.matrix.rows(); ++a) {
    J row = J::array();
    for (int b = 0; b < cov.matrix.cols(); ++b) row.push_back(cov.matrix(a, b));
    matrix.push_back(row);
  }
  return J{{"parameters", cov.parameters}, {"matrix", matrix}, {"unit", "products of the parameters' file units"}};
}

CovarianceSection CovarianceFromJson(const J& j) {
  CovarianceSection cov;
  if (j.contains("parameters")) cov.parameters = j["parameters"].get<std::vector<std::string>>();
  const int n = static_cast<int>(cov.parameters.size());
  cov.matrix = Eigen::MatrixXd::Zero(n, n);
  if (j.contains("matrix")) {
    const J& m = j["matrix"];
    for (int a = 0; a < n && a < static_cast<int>(m.size()); ++a)
      for (int b = 0; b < n && b < static_cast<int>(m[a].size()); ++b) cov.matrix(a, b) = m[a][b].get<double>();
  }
  return cov;
}

J Ieee952ToJson(const Ieee952Section& f) {
  if (f.undetermined) return J{{"undetermined", true}, {"why", f.why}};
  J j = J::object();
  j["rate_table_stations"] = f.rate_table_stations;
  j["scale_factor"] = FigureToJson(f.scale_factor);
  j["scale_factor_error_ppm"] = FigureToJson(f.scale_factor_error_ppm);
  j["line_bias_deg_h"] = f.line_bias_deg_h;
  if (f.cos_loss_ppm) j["cos_loss_ppm"] = *f.cos_loss_ppm;
  if (f.theta_mrad) j["theta_mrad"] = *f.theta_mrad;
  j["nonlinearity_ppm"] = FigureToJson(f.nonlinearity_ppm);
  j["nonlinearity_separate_ppm"] = FigureToJson(f.nonlinearity_separate_ppm);
  j["asymmetry_ppm"] = FigureToJson(f.asymmetry_ppm);
  if (f.scale_factor_instrument) j["scale_factor_instrument"] = FigureToJson(*f.scale_factor_instrument);
  return j;
}

Ieee952Section Ieee952FromJson(const J& j) {
  Ieee952Section f;
  f.undetermined = Get(j, "undetermined", false);
  f.why = Get<std::string>(j, "why", "");
  f.rate_table_stations = GetInt(j, "rate_table_stations");
  const J none = J::object();
  auto figure = [&](const char* key) { return FigureFromJson(j.contains(key) ? j[key] : none); };
  f.scale_factor = figure("scale_factor");
  f.scale_factor_error_ppm = figure("scale_factor_error_ppm");
  f.line_bias_deg_h = Get(j, "line_bias_deg_h", 0.0);
  f.cos_loss_ppm = GetOptional(j, "cos_loss_ppm");
  f.theta_mrad = GetOptional(j, "theta_mrad");
  f.nonlinearity_ppm = figure("nonlinearity_ppm");
  f.nonlinearity_separate_ppm = j.contains("nonlinearity_separate_ppm") ? figure("nonlinearity_separate_ppm")
                                                                      : Ieee952Figure::Undetermined("not in this spec");
  f.asymmetry_ppm = figure("asymmetry_ppm");
  if (j.contains("scale_factor_instrument")) f.scale_factor_instrument = figure("scale_factor_instrument");
  return f;
}

J ProvenanceToJson(const ProvenanceSection& p) {
  J j = J::object();
  j["plan"] = p.plan;
  J data = J::array();
  for (const auto& d : p.data) {
    J entry{{"file", d.file}, {"sha256", d.sha256}, {"rows", d.rows}};
    if (d.imported) entry["imported_from"] = ImportRecordToJson(*d.imported);
    if (!d.station.empty()) entry["station"] = d.station;
    data.push_back(entry);
  }
  j["data"] = data;
  if (!p.nominal.empty()) j["nominal"] = p.nominal;
  j["gyrocal_version"] = p.gyrocal_version;
  j["command"] = p.command;
  j["time_utc"] = p.time_utc;
  if (!p.test_date.empty()) j["test_date"] = p.test_date;
  j["test_date_source"] = p.test_date_source.empty() ? "not given" : p.test_date_source;
  if (!p.lot.empty()) j["lot"] = p.lot;
  if (!p.data_edits.empty()) j["data_edits"] = p.data_edits;
  return j;
}

ProvenanceSection ProvenanceFromJson(const J& j) {
  ProvenanceSection p;
  p.plan = Get<std::string>(j, "plan", "");
  if (j.contains("data"))
    for (const auto& d : j["data"]) {
      p.data.push_back({Get<std::string>(d, "file", ""), Get<std::string>(d, "sha256", ""),
                        static_cast<int64_t>(Get<double>(d, "rows", 0.0)), std::nullopt, ""});
      if (d.contains("imported_from")) p.data.back().imported = ImportRecordFromJson(d["imported_from"]);
      p.data.back().station = Get<std::string>(d, "station", "");
    }
  p.nominal = Get<std::string>(j, "nominal", "");
  p.gyrocal_version = Get<std::string>(j, "gyrocal_version", "");
  p.command = Get<std::string>(j, "command", "");
  p.time_utc = Get<std::string>(j, "time_utc", "");
  p.test_date = Get<std::string>(j, "test_date", "");
  p.test_date_source = Get<std::string>(j, "test_date_source", "");
  p.lot = Get<std::string>(j, "lot", "");
  if (j.contains("data_edits")) p.data_edits = j["data_edits"].get<std::vector<std::string>>();
  return p;
}

J ImportRecordToJson(const ImportRecord& r) {
  J raw = J::array();
  for (const auto& f : r.raw) raw.push_back(J{{"file", f.file}, {"sha256", f.sha256}, {"rows", f.rows}});
  J j{{"raw", raw}, {"columns", r.columns}};
  if (r.output_scale)
    j["output_scale"] = J{{"value", *r.output_scale}, {"unit", r.output_scale_unit}, {"zero", r.output_zero},
                          {"note", "canonical output = (source - zero) / value, in the unit's input"}};
  j["syntax"] = r.syntax;
  return j;
}

ImportRecord ImportRecordFromJson(const J& j) {
  ImportRecord r;
  if (j.contains("raw"))
    for (const auto& f : j["raw"])
      r.raw.push_back({Get<std::string>(f, "file", ""), Get<std::string>(f, "sha256", ""),
                       static_cast<int64_t>(Get<double>(f, "rows", 0.0))});
  r.columns = Get<std::string>(j, "columns", "");
  if (j.contains("output_scale")) {
    const J& s = j["output_scale"];
    r.output_scale = Get<double>(s, "value", 0.0);
    r.output_scale_unit = Get<std::string>(s, "unit", "");
    r.output_zero = Get<double>(s, "zero", 0.0);
  }
  r.syntax = Get<std::string>(j, "syntax", "");
  return r;
}

}  // namespace gyrocal
