#include "calib/thermal.h"

#include <algorithm>
#include <cmath>

namespace gyrocal {

namespace {

constexpr std::array<const char*, 3> kBiasTerms = {"bias_deg_h", "bias_T1_deg_h_per_C", "bias_T2_deg_h_per_C2"};
constexpr std::array<const char*, 3> kScaleFactorTerms = {"eps_K_ppm", "eps_K_T1_ppm_per_C", nullptr};

const std::array<const char*, 3>& TermsOf(ThermalCurveKind kind) {
  return kind == ThermalCurveKind::kBias ? kBiasTerms : kScaleFactorTerms;
}

// The curve of the model at dT for the blocks b: the one home of each curve
// is calib/model.h.
double CurveValue(ThermalCurveKind kind, const ModelBlocks& b, double dT_C) {
  return kind == ThermalCurveKind::kBias ? ThermalBias_deg_h(b.bias, dT_C) : ThermalScaleFactorError_ppm(b.sf, dT_C);
}

void SetFileValue(int k, double file_value, ModelBlocks* b) {
  b->Block(kParams[k].block)[kParams[k].index] = file_value * kParams[k].file_to_model;
}

// d curve / d term k (file units) at dT: the curve is linear in its terms,
// so it is the curve of the term's unit vector.
double Gradient(ThermalCurveKind kind, int k, double dT_C) {
  ModelBlocks unit;
  SetFileValue(k, 1.0, &unit);
  return CurveValue(kind, unit, dT_C);
}

// Where term k stands in the spec's covariance, or -1.
int CovarianceIndex(const Spec& spec, int k) {
  if (!spec.covariance) return -1;
  const auto& p = spec.covariance->parameters;
  const auto it = std::find(p.begin(), p.end(), kParams[k].key);
  return it == p.end() ? -1 : static_cast<int>(it - p.begin());
}

void AddBasis(const std::string& what, std::string* basis) { *basis += (basis->empty() ? "" : "; ") + what; }

// The estimated terms into the covariance block, or, when the covariance
// lacks one, every estimated term into the linear sum.
void SetEstimatedTerms(const Spec& spec, const std::vector<int>& estimated, ThermalCurve* c) {
  bool all_in = !estimated.empty();
  for (int k : estimated) all_in = all_in && CovarianceIndex(spec, k) >= 0;
  if (!all_in) {
    for (int k : estimated) c->linear_terms.push_back({k, *spec.parameters[k].sigma});
    if (!estimated.empty())
      AddBasis("the spec's covariance lacks its terms: their sigmas added linearly (true for any correlation)",
               &c->basis);
    return;
  }
  const int n = static_cast<int>(estimated.size());
  c->covariance_terms = estimated;
  c->covariance.resize(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      c->covariance(a, b) =
          spec.covariance->matrix(CovarianceIndex(spec, estimated[a]), CovarianceIndex(spec, estimated[b]));
}

}  // namespace

ThermalCurve ThermalCurveOf(const Spec& spec, ThermalCurveKind kind) {
  ThermalCurve c;
  c.kind = kind;
  c.T_ref_C = spec.T_ref_C;
  std::vector<int> estimated;
  std::string untested;
  for (const char* key : TermsOf(kind)) {
    if (!key) continue;
    const int k = ParamIndex(key);
    const Estimate& e = spec.parameters[k];
    if (e.undetermined) {
      if (c.undetermined_term.empty()) {
        c.undetermined_term = key;
        c.held_at_nominal = e.held_from == "nominal";
      }
      continue;
    }
    if (e.not_significant) {
      SetFileValue(k, e.tested_value, &c.values);
      c.linear_terms.push_back({k, e.tested_sigma});
      AddBasis(std::string(key) + " not shown by the data: the value and sigma of the fit that included it, its "
                                  "sigma added linearly",
               &c.basis);
      continue;
    }
    SetFileValue(k, e.value, &c.values);
    if (e.fixed) {
      AddBasis(std::string(key) + " held at its value by the user (--fix), not measured", &c.basis);
    } else if (e.sigma) {
      estimated.push_back(k);
    } else {
      c.has_sigma = false;
      if (untested.empty()) untested = key;
    }
  }
  if (!untested.empty() && c.undetermined_term.empty() && (!estimated.empty() || spec.fit)) {
    c.undetermined_term = untested;
    c.untested = true;
  }
  SetEstimatedTerms(spec, estimated, &c);
  return c;
}

ThermalCurvePoint ThermalCurve::At(double T_C) const {
  const double dT = T_C - T_ref_C;
  ThermalCurvePoint p;
  p.value = CurveValue(kind, values, dT);
  if (!has_sigma) return p;
  const int n = static_cast<int>(covariance_terms.size());
  Eigen::VectorXd g(n);
  for (int a = 0; a < n; ++a) g(a) = Gradient(kind, covariance_terms[a], dT);
  double sigma = n > 0 ? std::sqrt(std::max(0.0, g.dot(covariance * g))) : 0.0;
  for (const auto& [k, s] : linear_terms) sigma += std::abs(Gradient(kind, k, dT)) * s;
  p.sigma = sigma;
  return p;
}

std::optional<std::array<double, 2>> FitTemperatureSpan_C(const Spec& spec) {
  if (!spec.fit) return std::nullopt;
  std::optional<std::array<double, 2>> span;
  const auto take = [&](double lo, double hi) {
    if (!span) span = std::array<double, 2>{lo, hi};
    (*span)[0] = std::min((*span)[0], lo);
    (*span)[1] = std::max((*span)[1], hi);
  };
  for (const RunFitSummary& run : spec.fit->per_run)
    for (const StationFitRow& st : run.stations) {
      if (st.faults.excluded || st.bins == 0) continue;
      if (st.temp_span_C)
        take((*st.temp_span_C)[0], (*st.temp_span_C)[1]);
      else
        take(st.temp_C, st.temp_C);
    }
  return span;
}

}  // namespace gyrocal
