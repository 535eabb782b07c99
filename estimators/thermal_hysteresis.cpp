#include "estimators/thermal_hysteresis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "calib/spec.h"
#include "estimators/fit.h"
#include "estimators/fitted_spec.h"
#include "estimators/noise_model.h"
#include "estimators/residuals.h"
#include "estimators/state_space_whitening.h"

namespace gyrocal {

namespace {

struct Ramp {
  std::vector<int> bins;  // static bins of the ramp's stations
  double lo = INFINITY, hi = -INFINITY;
};

// The static bins of heating (sign > 0) or cooling (sign < 0) stations.
Ramp RampBins(const Plan& plan, const std::vector<Bin>& bins, int sign) {
  Ramp r;
  for (int i = 0; i < static_cast<int>(bins.size()); ++i) {
    const Station& st = plan.stations[bins[i].station];
    if (st.table_rate_deg_s != 0.0 || st.temp_ramp_C_per_min * sign <= 0.0) continue;
    r.bins.push_back(i);
    r.lo = std::min(r.lo, bins[i].temp_mean_C);
    r.hi = std::max(r.hi, bins[i].temp_mean_C);
  }
  return r;
}

// The ramp's bins inside [lo, hi] and their sample weights (summing to sign).
std::vector<std::pair<int, double>> Weights(const std::vector<Bin>& bins, const Ramp& r, double lo, double hi,
                                            double sign) {
  std::vector<std::pair<int, double>> w;
  double total = 0;
  for (int i : r.bins)
    if (bins[i].temp_mean_C >= lo && bins[i].temp_mean_C <= hi) {
      w.push_back({i, static_cast<double>(bins[i].samples)});
      total += static_cast<double>(bins[i].samples);
    }
  for (auto& [i, x] : w) x *= sign / total;
  return w;
}

// w' Sigma w over the bins' noise covariance.
double NoiseVariance(const std::vector<std::pair<int, double>>& w, const BinCovariance& cov) {
  if (cov.structural) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(cov.diag.size());
    for (const auto& [i, x] : w) v(i) = x;
    return cov.structural->Adjoint(v).squaredNorm();
  }
  double var = 0;
  for (const auto& [i, a] : w)
    for (const auto& [j, b] : w) var += a * b * cov.at(i, j);
  return var;
}

// sum_i w_i (f_i - D_Tdot dT/dt_i): the weighted model prediction without
// its rate part.
double SteadyPrediction(const std::vector<std::pair<int, double>>& w, const std::vector<Bin>& bins, ModelBlocks b,
                        double T_ref_C, double full_scale_deg_h) {
  b.bias[kBiasTdot_deg_h_per_C_min] = 0.0;
  double s = 0;
  for (const auto& [i, x] : w) s += x * PredictBin_deg_h(b.sf, b.bias, b.mis, bins[i], T_ref_C, full_scale_deg_h);
  return s;
}

// The variance the fitted parameters' errors give sum_i w_i (f_i - D_Tdot
// dT/dt_i): g' C g with g by central differences (the steady prediction is
// nearly linear in the parameters).
double ParameterVariance(const std::vector<std::pair<int, double>>& w, const std::vector<Bin>& bins,
                         const FitResult& fit, double T_ref_C, double full_scale_deg_h) {
  const auto& d = fit.id.determined;
  const int m = static_cast<int>(d.size());
  if (m == 0 || fit.id.covariance.rows() != m) return 0.0;
  Eigen::VectorXd g(m);
  for (int a = 0; a < m; ++a) {
    const int k = d[a];
    const double h = std::max(1e-6, 1e-3 * fit.sigma[k].value_or(1.0)) * kParams[k].file_to_model;
    ModelBlocks up = fit.blocks, down = fit.blocks;
    up.Block(kParams[k].block)[kParams[k].index] += h;
    down.Block(kParams[k].block)[kParams[k].index] -= h;
    g(a) = (SteadyPrediction(w, bins, up, T_ref_C, full_scale_deg_h) -
            SteadyPrediction(w, bins, down, T_ref_C, full_scale_deg_h)) /
           (2.0 * h / kParams[k].file_to_model);
  }
  return std::max(0.0, g.dot(fit.id.covariance * g));
}

double MeanRate(const std::vector<std::pair<int, double>>& w, const std::vector<Bin>& bins) {
  double s = 0, total = 0;
  for (const auto& [i, x] : w) {
    s += std::abs(x) * bins[i].dTdt_C_per_min;
    total += std::abs(x);
  }
  return s / total;
}

// D_Tdot's part of the figure, D_Tdot (rate_heat - rate_cool).
void SetModelPart(const FitResult& fit, HysteresisFigure* h) {
  const int k = ParamIndex("bias_Tdot_deg_h_per_C_min");
  const double dr = h->heating_rate_C_per_min - h->cooling_rate_C_per_min;
  if (fit.sigma[k]) {
    h->model_available = true;
    h->model_deg_h = FileValue(fit.blocks, k) * dr;
    h->model_sigma_deg_h = *fit.sigma[k] * std::abs(dr);
  } else if (fit.tests[k].dropped) {
    h->model_available = true;
    h->model_note = "bias_Tdot_deg_h_per_C_min not shown by the data: the model holds it at 0";
  } else {
    h->model_note = "bias_Tdot_deg_h_per_C_min undetermined";
  }
}

}  // namespace

HysteresisFigure HysteresisFromBins(const Plan& plan, const std::vector<Bin>& bins, const BinCovariance& bin_cov,
                                    const FitResult& fit, double T_ref_C, double full_scale_deg_h) {
  HysteresisFigure h;
  const Ramp heat = RampBins(plan, bins, +1), cool = RampBins(plan, bins, -1);
  h.ramps = !heat.bins.empty() && !cool.bins.empty();
  if (!h.ramps) return h;
  h.T_lo_C = std::max(heat.lo, cool.lo);
  h.T_hi_C = std::min(heat.hi, cool.hi);
  std::vector<std::pair<int, double>> w = Weights(bins, heat, h.T_lo_C, h.T_hi_C, +1.0);
  const std::vector<std::pair<int, double>> wc = Weights(bins, cool, h.T_lo_C, h.T_hi_C, -1.0);
  h.heating_bins = static_cast<int>(w.size());
  h.cooling_bins = static_cast<int>(wc.size());
  if (h.heating_bins < 2 || h.cooling_bins < 2) {
    h.why_not = "the heating and cooling ramps share fewer than two bins each of temperature";
    return h;
  }
  h.available = true;
  h.heating_rate_C_per_min = MeanRate(w, bins);
  h.cooling_rate_C_per_min = MeanRate(wc, bins);
  w.insert(w.end(), wc.begin(), wc.end());
  double measured = 0, predicted = 0;
  for (const auto& [i, x] : w) {
    measured += x * bins[i].mean_output_deg_h;
    predicted += x * PredictBin_deg_h(fit.blocks.sf, fit.blocks.bias, fit.blocks.mis, bins[i], T_ref_C,
                                      full_scale_deg_h);
  }
  const double noise_sigma = fit.sigma_scale * std::sqrt(NoiseVariance(w, bin_cov));
  h.measured_deg_h = measured - SteadyPrediction(w, bins, fit.blocks, T_ref_C, full_scale_deg_h);
  h.measured_sigma_deg_h =
      std::sqrt(noise_sigma * noise_sigma + ParameterVariance(w, bins, fit, T_ref_C, full_scale_deg_h));
  h.beyond_model_deg_h = measured - predicted;
  h.beyond_model_sigma_deg_h = noise_sigma;
  SetModelPart(fit, &h);
  return h;
}

namespace {

using J = nlohmann::ordered_json;

J ValueSigma(double value, double sigma) { return J{{"value", value}, {"sigma", sigma}}; }

// The runs' figures combined: means, sigma sqrt(sum sigma^2) / n.
HysteresisFigure Combined(const std::vector<const HysteresisFigure*>& figs) {
  HysteresisFigure h = *figs.front();
  if (figs.size() == 1) return h;
  const double n = static_cast<double>(figs.size());
  const auto mean = [&](double HysteresisFigure::*m, double HysteresisFigure::*s, double* value, double* sigma) {
    double v = 0, var = 0;
    for (const HysteresisFigure* f : figs) {
      v += f->*m / n;
      var += std::pow(f->*s, 2);
    }
    *value = v;
    *sigma = std::sqrt(var) / n;
  };
  mean(&HysteresisFigure::measured_deg_h, &HysteresisFigure::measured_sigma_deg_h, &h.measured_deg_h,
       &h.measured_sigma_deg_h);
  mean(&HysteresisFigure::model_deg_h, &HysteresisFigure::model_sigma_deg_h, &h.model_deg_h, &h.model_sigma_deg_h);
  mean(&HysteresisFigure::beyond_model_deg_h, &HysteresisFigure::beyond_model_sigma_deg_h, &h.beyond_model_deg_h,
       &h.beyond_model_sigma_deg_h);
  return h;
}

J SectionOf(const HysteresisFigure& h, int runs) {
  if (!h.available) return J{{"undetermined", true}, {"why", h.why_not}};
  J j = J::object();
  j["T_range_C"] = J::array({h.T_lo_C, h.T_hi_C});
  j["heating"] = J{{"bins", h.heating_bins}, {"rate_C_per_min", h.heating_rate_C_per_min}};
  j["cooling"] = J{{"bins", h.cooling_bins}, {"rate_C_per_min", h.cooling_rate_C_per_min}};
  j["measured_deg_h"] = ValueSigma(h.measured_deg_h, h.measured_sigma_deg_h);
  if (h.model_available) {
    j["model_deg_h"] = ValueSigma(h.model_deg_h, h.model_sigma_deg_h);
    if (!h.model_note.empty()) j["model_deg_h"]["note"] = h.model_note;
  } else {
    j["model_deg_h"] = J{{"undetermined", true}, {"note", h.model_note}};
  }
  j["beyond_model_deg_h"] = ValueSigma(h.beyond_model_deg_h, h.beyond_model_sigma_deg_h);
  if (runs > 1) j["runs"] = runs;
  j["note"] = "bias while heating minus bias while cooling at equal temperature, over the temperatures both ramps "
              "cover: sample-weighted means of each ramp's bins with the fitted steady bias curve taken out; "
              "model_deg_h is D_Tdot (rate_heating - rate_cooling), beyond_model_deg_h the ramps' mean residuals' "
              "difference";
  return j;
}

}  // namespace

void RecordThermalHysteresis(const std::vector<RunFit>& runs, Spec* spec) {
  std::vector<const HysteresisFigure*> figs;
  const HysteresisFigure* any = nullptr;
  for (const RunFit& r : runs) {
    if (!r.fit.hysteresis.ramps) continue;
    any = &r.fit.hysteresis;
    if (r.fit.hysteresis.available) figs.push_back(&r.fit.hysteresis);
  }
  if (!any) return;
  HysteresisFigure h = figs.empty() ? *any : Combined(figs);
  // D_Tdot's part from the spec's own bias_Tdot: the campaign's estimate,
  // its sigma with every share the spec gives it (a run's first fit's
  // sigma was 2-4 times smaller, before the noise model and the held terms).
  const Estimate& tdot = spec->Param("bias_Tdot_deg_h_per_C_min");
  if (h.model_available && tdot.sigma && !tdot.undetermined && !tdot.not_significant) {
    const double dr = h.heating_rate_C_per_min - h.cooling_rate_C_per_min;
    h.model_deg_h = tdot.value * dr;
    h.model_sigma_deg_h = *tdot.sigma * std::abs(dr);
  }
  spec->extra.emplace_back("thermal_hysteresis", SectionOf(h, static_cast<int>(figs.size())).dump());
  if (!h.available || !(h.beyond_model_sigma_deg_h > 0) || !spec->fit) return;
  const double z = h.beyond_model_deg_h / h.beyond_model_sigma_deg_h;
  if (std::abs(z) <= kHysteresisWarnSigmas) return;
  char note[400];
  std::snprintf(note, sizeof note,
                "%sthe heating and cooling ramps differ at equal temperature by %.3g +/- %.2g deg/h beyond the "
                "model's D_Tdot part (%.1f sigma): a thermal hysteresis or lag the model lacks",
                kWarningPrefix, h.beyond_model_deg_h, h.beyond_model_sigma_deg_h, z);
  spec->fit->notes.push_back(note);
}

}  // namespace gyrocal
