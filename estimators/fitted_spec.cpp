#include "estimators/fitted_spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "calib/error.h"
#include "estimators/noise_fit.h"
#include "estimators/term_selection.h"
#include "gyrocal/version.h"

namespace gyrocal {

namespace {

// A term the fits held: fixed by the user, not shown by the data (dropped
// in every run; its test combined like an estimate), or undetermined.
void SetHeldTerm(const std::vector<RunFit>& runs, int k, Estimate* e) {
  const FitResult& first = runs.front().fit;
  if (first.off[k]) return;  // not in the model
  e->value = FileValue(first.blocks, k);
  if (first.fixed[k]) {
    e->fixed = true;
    return;
  }
  bool dropped = true;
  for (const auto& r : runs) dropped = dropped && r.fit.tests[k].dropped;
  if (!dropped) {
    e->undetermined = true;
    return;
  }
  const double n = static_cast<double>(runs.size());
  double var = 0;
  for (const auto& r : runs) {
    e->tested_value += r.fit.tests[k].value / n;
    var += std::pow(r.fit.tests[k].sigma, 2);
  }
  e->not_significant = true;
  e->tested_sigma = std::sqrt(var) / n;
  e->bound_95 = Bound95(e->tested_value, e->tested_sigma);
}

}  // namespace

CampaignEstimate CombineRuns(const std::vector<RunFit>& runs) {
  CampaignEstimate out;
  const int n = static_cast<int>(runs.size());
  for (int k = 0; k < kNumParams; ++k) {
    bool determined = true;
    for (const auto& r : runs) determined = determined && r.fit.id.is_determined[k];
    Estimate& e = out.parameters[k];
    if (!determined) {
      SetHeldTerm(runs, k, &e);
      continue;
    }
    out.determined.push_back(k);
    double mean = 0, within = 0;
    for (const auto& r : runs) {
      mean += FileValue(r.fit.blocks, k) / n;
      within += std::pow(*r.fit.sigma[k], 2);
    }
    double between = 0;
    for (const auto& r : runs)
      between += std::pow(FileValue(r.fit.blocks, k) - mean, 2);
    const double sd = n > 1 ? std::sqrt(between / (n - 1)) : 0.0;
    e.value = mean;
    e.sigma = std::max(sd / std::sqrt(n), std::sqrt(within) / n);
    if (n > 1 && std::string(kParams[k].key) == "bias_deg_h") out.bias_repeatability_deg_h = sd;
    if (n > 1 && std::string(kParams[k].key) == "eps_K_ppm") out.eps_K_repeatability_ppm = sd;
  }
  // Mean of the runs' covariances over the common determined set, rescaled
  // so its diagonal is the combined sigma^2.
  const int m = static_cast<int>(out.determined.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(m, m);
  for (const auto& r : runs) {
    const auto& d = r.fit.id.determined;
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        const int ia = static_cast<int>(std::find(d.begin(), d.end(), out.determined[a]) - d.begin());
        const int ib = static_cast<int>(std::find(d.begin(), d.end(), out.determined[b]) - d.begin());
        C(a, b) += r.fit.id.covariance(ia, ib) / (double(n) * n);
      }
  }
  for (int a = 0; a < m; ++a) {
    const double s = *out.parameters[out.determined[a]].sigma / std::sqrt(C(a, a));
    C.row(a) *= s;
    C.col(a) *= s;
  }
  out.covariance = C;
  return out;
}

namespace {

std::array<Estimate, kParams.size()> RunParameters(const FitResult& f) {
  std::array<Estimate, kParams.size()> p{};
  for (int k = 0; k < kNumParams; ++k) {
    if (f.off[k]) continue;
    if (!f.sigma[k]) {
      p[k].undetermined = true;  // written without a number
      continue;
    }
    p[k].value = FileValue(f.blocks, k);
    p[k].sigma = *f.sigma[k];
  }
  return p;
}

RunFitSummary RunSummary(const FitResult& f, const FitOptions& options) {
  RunFitSummary s;
  s.residuals = f.residuals;
  s.parameters_estimated = static_cast<int>(f.id.determined.size());
  s.chi2 = f.chi2;
  s.dof = f.dof;
  s.residual_rms_whitened = f.residuals > 0 ? std::sqrt(f.chi2 / f.residuals) : 0.0;
  s.sigma_scale = f.sigma_scale;
  s.noise_model = f.noise_model;
  s.loss = options.loss == FitOptions::Loss::kNone    ? "none"
           : options.loss == FitOptions::Loss::kHuber ? "huber"
                                                      : "cauchy";
  if (options.loss != FitOptions::Loss::kNone) s.loss_scale_sigma = options.loss_scale;
  s.solver = f.solver_report;
  std::vector<std::string> down;
  for (const auto& st : f.stations) {
    s.stations.push_back({st.id, st.bins, st.residual_deg_h, st.normalized, st.table_rate_deg_s, st.temp_C,
                          st.reference_rate_deg_h, st.model_bias_deg_h, st.rate_table, 0, {}, st.temp_span_C,
                          st.temp_rate_C_per_min, st.temp_segments});
    if (st.downweighted) down.push_back(st.id);
  }
  if (options.loss != FitOptions::Loss::kNone) s.downweighted_stations = down;
  return s;
}

FitSection FitSectionOf(const Plan& plan, const std::vector<RunFit>& runs, const CampaignEstimate& est,
                        const FitOptions& options, const std::string& noise_source) {
  FitSection fit;
  fit.noise_section = noise_source;
  fit.runs = static_cast<int>(runs.size());
  for (const auto& r : runs) {
    fit.per_run.push_back(RunSummary(r.fit, options));
    for (StationFitRow& row : fit.per_run.back().stations) {
      const std::vector<int64_t>& missing = r.observations.missing_samples;
      for (size_t si = 0; si < missing.size(); ++si)
        if (row.id == plan.stations[si].id) row.missing_samples = missing[si];
      const int si = plan.FindStation(row.id);
      if (si >= 0 && static_cast<size_t>(si) < r.observations.faults.size()) row.faults = r.observations.faults[si];
    }
    if (runs.size() > 1) {
      fit.per_run.back().data = r.observations.data_path;
      fit.per_run.back().parameters = RunParameters(r.fit);
    }
  }
  if (runs.size() > 1) {
    fit.bias_repeatability_deg_h = est.bias_repeatability_deg_h;
    fit.eps_K_repeatability_ppm = est.eps_K_repeatability_ppm;
    fit.combination = "value: mean of the runs; sigma: max(scatter / sqrt(runs), sqrt(sum sigma_i^2) / runs)";
  }
  return fit;
}

// The test date: the data's earliest timestamp when its time_s is Unix time
// (2000 to 2100), else the one given, else none. Never the time of the fit.
void SetTestDate(const std::vector<RunFit>& runs, const Provenance& prov, ProvenanceSection* p) {
  double earliest = INFINITY;
  for (const RunFit& r : runs) earliest = std::min(earliest, r.observations.first_time_s);
  if (earliest >= 946684800.0 && earliest < 4102444800.0) {
    const std::time_t t = static_cast<std::time_t>(earliest);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    p->test_date = buf;
    p->test_date_source = "the data's earliest timestamp (time_s in Unix time)";
  } else if (!prov.test_date.empty()) {
    p->test_date = prov.test_date;
    p->test_date_source = "given with --test-date";
  } else {
    p->test_date_source = "not given";
  }
}

ProvenanceSection ProvenanceOf(const Plan& plan, const std::vector<RunFit>& runs, const Provenance& prov) {
  ProvenanceSection p;
  p.plan = prov.plan_path;
  for (const auto& r : runs)
    p.data.push_back({r.observations.data_path, r.observations.sha256, r.observations.rows, r.observations.imported, ""});
  // A station's own log (the plan's data:), after the runs: its samples
  // gave the noise terms.
  for (const auto& r : runs)
    for (const AllanSamples& a : r.observations.allan)
      if (!a.data_path.empty())
        p.data.push_back({a.data_path, a.sha256, a.rows, std::nullopt, plan.stations[a.station].id});
  p.nominal = prov.nominal_path;
  p.gyrocal_version = GYROCAL_VERSION;
  p.command = prov.command;
  p.time_utc = prov.time_utc;
  SetTestDate(runs, prov, &p);
  p.lot = prov.lot;
  return p;
}

// K in the unit the instrument gives: the import divided its output by K0
// (mV per deg/s), so it gives K0 K of that unit per input.
std::optional<Ieee952Figure> InstrumentScaleFactor(const std::optional<ImportRecord>& imported,
                                                   const Ieee952Section& f) {
  if (!imported || !imported->output_scale || f.undetermined || f.scale_factor.undetermined) return std::nullopt;
  const double k0 = *imported->output_scale;
  Ieee952Figure k = f.scale_factor;
  k.value *= k0;
  if (k.sigma) *k.sigma *= std::abs(k0);
  k.unit = imported->output_scale_unit;
  k.note = imported->output_scale_unit + " about IRA: the line's K times the nominal " + MessageNumber(k0) + " " +
           imported->output_scale_unit + " the import scaled the output by";
  return k;
}

}  // namespace

Ieee952Section Ieee952Of(const Ieee952Figures& f, const Spec& spec) {
  Ieee952Section s;
  if (!f.available) {
    s.undetermined = true;
    s.why = f.why_not;
    return s;
  }
  s.rate_table_stations = f.stations;
  s.scale_factor = {false, "", f.scale_factor, f.scale_factor_sigma, std::nullopt,
                    "output deg/h per input deg/h about IRA (least-squares line)", ""};
  if (f.mounts_left_out > 0)  // why a figure rests on fewer stations than the plan's rates
    s.scale_factor.note = "output deg/h per input deg/h about IRA (least-squares line over the rate stations of one "
                          "mount, as IEEE 952's test; " + std::to_string(f.mounts_left_out) +
                          " at other mounts left out: gravity and the g-terms move the output between mounts)";
  const Estimate &tx = spec.Param("theta_x_mrad"), &ty = spec.Param("theta_y_mrad");
  if (!tx.undetermined || !ty.undetermined) {  // else the tests did not give the misalignment
    const double theta_mrad = std::hypot(tx.value, ty.value);
    s.theta_mrad = theta_mrad;
    s.cos_loss_ppm = 1e6 * (1.0 / std::cos(1e-3 * theta_mrad) - 1.0);
  }
  s.scale_factor_error_ppm = {false, "", (1.0 / f.scale_factor - 1.0) * 1e6,
                              f.scale_factor_sigma / (f.scale_factor * f.scale_factor) * 1e6, std::nullopt, "",
                              "about IRA, the nominal input axis: 1e6 (1/K - 1) of the line. eps_K_ppm is about IA; "
                              "1/K - 1 = (1 + eps_K)/cos(theta) - 1, so they differ by the cos loss of the "
                              "misalignment theta, cos_loss_ppm"};
  s.line_bias_deg_h = f.bias_deg_h;
  s.nonlinearity_ppm = {false, "", f.nonlinearity_ppm, std::nullopt, f.nonlinearity_floor_ppm, "",
                        "IEEE 952: the largest deviation of a station output from one least-squares line through "
                        "both signs, relative to that output (an asymmetry counts in it)"};
  if (f.separate_lines_available)
    s.nonlinearity_separate_ppm = {false, "", f.nonlinearity_separate_ppm, std::nullopt, f.nonlinearity_floor_ppm, "",
                                   "the same with a line for each sign of the rate: the asymmetry taken out"};
  else
    s.nonlinearity_separate_ppm = Ieee952Figure::Undetermined("needs two or more stations of each sign");
  if (f.asymmetry_available)
    s.asymmetry_ppm = {false, "", f.asymmetry_ppm, f.asymmetry_sigma_ppm, std::nullopt, "",
                       "(K+ - K-) / mean(K+, K-): positive when the positive-rate scale factor is larger"};
  else
    s.asymmetry_ppm = Ieee952Figure::Undetermined("needs two or more stations of each sign");
  return s;
}


Spec MakeFittedSpec(const Plan& plan, const Spec* nominal, const std::vector<RunFit>& runs,
                    const CampaignEstimate& est, double full_scale_deg_s, const Provenance& prov,
                    const FitOptions& options, const AllanNoise* allan) {
  Spec spec;
  if (nominal) {
    spec.gyro_model = nominal->gyro_model;
    spec.gyro_serial = nominal->gyro_serial;
  }
  spec.T_ref_C = plan.T_ref_C;
  spec.full_scale_deg_s = full_scale_deg_s;
  spec.parameters = est.parameters;
  // An undetermined term is held where the fit started: a non-zero value
  // there is the nominal's, not a measurement, and the spec says so.
  for (Estimate& e : spec.parameters)
    if (nominal && e.undetermined && e.value != 0.0) e.held_from = "nominal";
  // Noise: not estimated by this fit.
  for (int i = 0; i < kNoiseSize; ++i) {
    if (nominal) {
      spec.noise[i].value = nominal->noise[i].value;
    } else {
      spec.noise[i].undetermined = true;
    }
  }
  std::string noise_source = nominal ? "copied from the nominal spec (not estimated)" : "not estimated";
  if (allan) {
    noise_source = "Allan analysis of station " + allan->station;
    for (size_t i = 0; i < allan->notes.size(); ++i)
      noise_source += (i == 0 ? " (" : "; ") + allan->notes[i] + (i + 1 == allan->notes.size() ? ")" : "");
    ApplyNoiseFit(allan->fit, noise_source, &spec);
  }
  spec.fit = FitSectionOf(plan, runs, est, options, noise_source);
  CovarianceSection cov;
  for (int k : est.determined) cov.parameters.push_back(kParams[k].key);
  cov.matrix = est.covariance;
  spec.covariance = cov;
  spec.ieee952 = Ieee952Of(runs.front().fit.ieee952, spec);
  spec.ieee952->scale_factor_instrument = InstrumentScaleFactor(runs.front().observations.imported, *spec.ieee952);
  spec.provenance = ProvenanceOf(plan, runs, prov);
  return spec;
}

}  // namespace gyrocal
