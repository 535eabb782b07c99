#include "estimators/fitted_spec.h"

#include <cmath>
#include <cstdio>

#include "estimators/noise_fit.h"
#include "gyrocal/version.h"

namespace gyrocal {

CampaignEstimate CombineRuns(const std::vector<RunFit>& runs, const Spec* nominal) {
  CampaignEstimate out;
  const int n = static_cast<int>(runs.size());
  const ModelBlocks held = nominal ? nominal->Blocks() : ModelBlocks{};
  for (int k = 0; k < kNumParams; ++k) {
    bool determined = true;
    for (const auto& r : runs) determined = determined && r.fit.id.is_determined[k];
    Estimate& e = out.parameters[k];
    if (!determined) {
      e.undetermined = true;
      e.value = held.Block(kParams[k].block)[kParams[k].index] / kParams[k].file_to_model;
      continue;
    }
    out.determined.push_back(k);
    double mean = 0, within = 0;
    for (const auto& r : runs) {
      mean += r.fit.blocks.Block(kParams[k].block)[kParams[k].index] / kParams[k].file_to_model / n;
      within += std::pow(*r.fit.sigma[k], 2);
    }
    double between = 0;
    for (const auto& r : runs)
      between += std::pow(r.fit.blocks.Block(kParams[k].block)[kParams[k].index] / kParams[k].file_to_model - mean, 2);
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

using J = nlohmann::ordered_json;

J RunParameters(const FitResult& f) {
  J p = J::object();
  for (int k = 0; k < kNumParams; ++k) {
    if (!f.sigma[k]) {
      p[kParams[k].key] = J{{"undetermined", true}};
      continue;
    }
    p[kParams[k].key] = J{{"value", f.blocks.Block(kParams[k].block)[kParams[k].index] / kParams[k].file_to_model},
                          {"sigma", *f.sigma[k]}};
  }
  return p;
}

J FitSection(const Plan& plan, const FitResult& f, const FitOptions& options, const Spec* nominal) {
  J fit = J::object();
  fit["residuals"] = f.residuals;
  fit["parameters_estimated"] = static_cast<int>(f.id.determined.size());
  fit["chi2"] = f.chi2;
  fit["dof"] = f.dof;
  if (f.dof > 0) fit["chi2_per_dof"] = f.chi2 / f.dof;
  fit["residual_rms_whitened"] = f.residuals > 0 ? std::sqrt(f.chi2 / f.residuals) : 0.0;
  fit["sigma_scale"] = f.sigma_scale;
  fit["noise_model"] = nominal ? "nominal spec noise terms (Allan variance at each bin length, full Gauss-Markov covariance)"
                               : "scatter inside each bin (white noise from successive differences)";
  fit["loss"] = options.loss == FitOptions::Loss::kNone    ? "none"
                : options.loss == FitOptions::Loss::kHuber ? "huber"
                                                           : "cauchy";
  if (options.loss != FitOptions::Loss::kNone) fit["loss_scale_sigma"] = options.loss_scale;
  fit["solver"] = f.solver_report;
  J stations = J::array();
  J down = J::array();
  for (const auto& s : f.stations) {
    stations.push_back(J{{"id", s.id},
                         {"bins", s.bins},
                         {"residual_deg_h", s.residual_deg_h},
                         {"normalized", s.normalized},
                         {"table_rate_deg_s", s.table_rate_deg_s},
                         {"temp_C", s.temp_C},
                         {"reference_rate_deg_h", s.reference_rate_deg_h},
                         {"model_bias_deg_h", s.model_bias_deg_h},
                         {"rate_table", s.rate_table}});
    if (s.downweighted) down.push_back(s.id);
  }
  fit["stations"] = stations;
  if (options.loss != FitOptions::Loss::kNone) fit["downweighted_stations"] = down;
  (void)plan;
  return fit;
}

J Ieee952Section(const Ieee952Figures& f) {
  J j = J::object();
  if (!f.available) {
    j["undetermined"] = true;
    j["why"] = f.why_not;
    return j;
  }
  j["rate_table_stations"] = f.stations;
  j["scale_factor"] = J{{"value", f.scale_factor}, {"sigma", f.scale_factor_sigma},
                        {"unit", "output deg/h per input deg/h (least-squares line, input about IRA)"}};
  j["scale_factor_error_ppm"] =
      J{{"value", (1.0 / f.scale_factor - 1.0) * 1e6}, {"sigma", f.scale_factor_sigma / (f.scale_factor * f.scale_factor) * 1e6}};
  j["line_bias_deg_h"] = f.bias_deg_h;
  j["nonlinearity_ppm"] = J{{"value", f.nonlinearity_ppm},
                            {"note", "largest deviation of a station output from the line, relative to that output; no sigma (a maximum)"}};
  if (f.asymmetry_available)
    j["asymmetry_ppm"] = J{{"value", f.asymmetry_ppm}, {"sigma", f.asymmetry_sigma_ppm},
                           {"note", "(K+ - K-) / mean(K+, K-): positive when the positive-rate scale factor is larger"}};
  else
    j["asymmetry_ppm"] = J{{"undetermined", true}, {"why", "needs two or more stations of each sign"}};
  return j;
}

}  // namespace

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
    ApplyNoiseFit(allan->fit, noise_source, &spec);
  }
  const FitResult& first = runs.front().fit;
  J fit = FitSection(plan, first, options, nominal);
  fit["noise_section"] = noise_source;
  if (runs.size() > 1) {
    fit = J::object();
    fit["runs"] = static_cast<int>(runs.size());
    J per_run = J::array();
    for (const auto& r : runs) {
      J one = FitSection(plan, r.fit, options, nominal);
      one["data"] = r.observations.data_path;
      one["parameters"] = RunParameters(r.fit);
      per_run.push_back(one);
    }
    fit["per_run"] = per_run;
    J rep = J::object();
    if (est.bias_repeatability_deg_h) rep["bias_deg_h"] = *est.bias_repeatability_deg_h;
    if (est.eps_K_repeatability_ppm) rep["eps_K_ppm"] = *est.eps_K_repeatability_ppm;
    rep["note"] = "standard deviation of the runs' estimates";
    fit["repeatability"] = rep;
    fit["noise_section"] = noise_source;
    fit["combination"] =
        "value: mean of the runs; sigma: max(scatter / sqrt(runs), sqrt(sum sigma_i^2) / runs)";
  }
  spec.extra["fit"] = fit;
  J cov = J::object();
  J names = J::array();
  for (int k : est.determined) names.push_back(kParams[k].key);
  cov["parameters"] = names;
  J matrix = J::array();
  for (int a = 0; a < est.covariance.rows(); ++a) {
    J row = J::array();
    for (int b = 0; b < est.covariance.cols(); ++b) row.push_back(est.covariance(a, b));
    matrix.push_back(row);
  }
  cov["matrix"] = matrix;
  cov["unit"] = "products of the parameters' file units";
  spec.extra["covariance"] = cov;
  spec.extra["ieee952"] = Ieee952Section(first.ieee952);
  J p = J::object();
  p["plan"] = prov.plan_path;
  J data = J::array();
  for (const auto& r : runs)
    data.push_back(J{{"file", r.observations.data_path}, {"sha256", r.observations.sha256}, {"rows", r.observations.rows}});
  p["data"] = data;
  if (!prov.nominal_path.empty()) p["nominal"] = prov.nominal_path;
  p["gyrocal_version"] = GYROCAL_VERSION;
  p["command"] = prov.command;
  p["time_utc"] = prov.time_utc;
  spec.extra["provenance"] = p;
  return spec;
}

}  // namespace gyrocal
