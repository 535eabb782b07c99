#include "report/noise_table.h"

#include "io/allan_table.h"

#include <cmath>
#include <cstdio>

#include "calib/params.h"
#include "report/rounding.h"

namespace gyrocal {

std::string NoiseTermTable(const NoiseFitResult& fit) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-20s %14s %12s  %-16s %s\n", "noise term", "value", "1-sigma", "unit",
                "tau range [s]");
  out += line;
  for (int k = 0; k < kNoiseSize; ++k) {
    const Estimate& t = fit.terms[k];
    if (t.undetermined) continue;
    // A term the choice kept for the curve's shape, visible at no one tau,
    // has no range: "-" (it printed "0 .. 0").
    char taus[64] = "-";
    if (t.tau_range_s) std::snprintf(taus, sizeof taus, "%.4g .. %.4g", (*t.tau_range_s)[0], (*t.tau_range_s)[1]);
    const Rounded r = RoundToSigma(t.value, t.sigma);
    std::snprintf(line, sizeof line, "%-20s %14s %12s  %-16s %s\n", kNoise[k].key, r.value.c_str(),
                  r.sigma.empty() ? "-" : r.sigma.c_str(), kNoise[k].unit, taus);
    out += line;
  }
  const std::string bounds = NoiseBoundsText(NoiseTermsWithBounds(fit));
  if (!bounds.empty()) out += bounds + "\n";
  if (!fit.alternative.empty()) out += "note: " + fit.alternative + "\n";
  auto read_out = [](const std::optional<double>& v, const std::optional<double>& sigma,
                     const std::array<double, 2>& taus, const char* none) {
    if (!v) return std::string(none);
    char text[120];
    std::snprintf(text, sizeof text, "%s (taus %.4g to %.4g s)", ValueWithSigma(*v, sigma).c_str(), taus[0], taus[1]);
    return std::string(text);
  };
  std::snprintf(line, sizeof line,
                "Annex C read-outs (one contiguous run of local slopes within 0.15 of the line's): N (-1/2 line at "
                "1 h) %s deg/sqrt(h), K (+1/2 line at 3 h) %s deg/h/sqrt(h), B (minimum / 0.664) %.6g deg/h\n",
                read_out(fit.N_slope_deg_rt_h, fit.N_slope_sigma, fit.N_slope_taus_s, "no -1/2 region").c_str(),
                read_out(fit.K_slope_deg_h_rt_h, fit.K_slope_sigma, fit.K_slope_taus_s, "no +1/2 region").c_str(),
                fit.B_floor_deg_h);
  out += line;
  return out;
}

std::string NoiseBoundsText(const std::array<Estimate, kNoiseSize>& terms) {
  std::string bounded, absent;
  for (int k = 0; k < kNoiseSize; ++k) {
    const Estimate& t = terms[k];
    if (!t.undetermined) continue;
    const std::optional<double> bound = t.upper_bound_k2 ? t.upper_bound_k2 : t.upper_bound;
    if (!bound) {
      absent += std::string(absent.empty() ? "" : ", ") + kNoise[k].key;
      continue;
    }
    bounded += std::string(bounded.empty() ? "" : "; ") + kNoise[k].key + " < " + UpperBoundText(*bound) + " " +
               kNoise[k].unit + (t.upper_bound_k2 ? " (k = 2)" : " (k = 1)");
  }
  std::string out;
  if (!bounded.empty()) out = "not shown by the data, at most: " + bounded;
  if (!absent.empty()) out += std::string(out.empty() ? "" : "; ") + "not detected: " + absent;
  return out;
}

std::string NoiseModelCheckTable(const NoiseModelCheck& c) {
  std::string out;
  char line[160];
  size_t fitted = 0;
  for (const TauCheck& t : c.taus) fitted += t.fitted;
  std::snprintf(line, sizeof line, "model against data: chi2/dof %s; inside the 68%% bounds at %zu of %zu fitted taus\n",
                c.chi2_per_dof ? RoundToSigma(*c.chi2_per_dof, std::nullopt).value.c_str() : "-",
                fitted - static_cast<size_t>(c.outside), fitted);
  out += line;
  std::snprintf(line, sizeof line, "%12s %14s %14s %12s  %s\n", "tau [s]", "data [deg/h]", "model [deg/h]",
                "model/data", "");
  out += line;
  for (const TauCheck& t : c.taus) {
    // Below the taus a sensor filter's mark was fitted over, the model says nothing.
    char model[32] = "-", ratio[32] = "-";
    if (std::isfinite(t.model_deg_h)) {
      std::snprintf(model, sizeof model, "%.4g", t.model_deg_h);
      std::snprintf(ratio, sizeof ratio, "%.3f", t.Ratio());
    }
    std::snprintf(line, sizeof line, "%12.4g %14.4g %14s %12s  %s\n", t.tau_s, t.data_deg_h, model, ratio,
                  !t.fitted ? "not fitted (sensor filter)" : t.missed ? "MISSED" : t.inside ? "" : "outside 68%");
    out += line;
  }
  return out;
}

std::string AllanTableText(const std::vector<AdevPoint>& adev, const std::string& unit) {
  std::vector<AllanTableRow> rows;
  for (const auto& p : adev) rows.push_back({p.tau_s, p.adev, p.adev_lo, p.adev_hi, p.clusters, p.edf, p.alpha});
  return AllanTableCsv(rows, unit);
}

}  // namespace gyrocal
