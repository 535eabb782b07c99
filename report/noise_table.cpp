#include "report/noise_table.h"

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
  std::string absent;
  for (int k = 0; k < kNoiseSize; ++k) {
    const Estimate& t = fit.terms[k];
    if (t.undetermined) {
      absent += std::string(absent.empty() ? "" : ", ") + kNoise[k].key;
      continue;
    }
    const std::array<double, 2> taus = t.tau_range_s.value_or(std::array<double, 2>{0, 0});
    const Rounded r = RoundToSigma(t.value, t.sigma);
    std::snprintf(line, sizeof line, "%-20s %14s %12s  %-16s %.4g .. %.4g\n", kNoise[k].key, r.value.c_str(),
                  r.sigma.empty() ? "-" : r.sigma.c_str(), kNoise[k].unit, taus[0], taus[1]);
    out += line;
  }
  if (!absent.empty()) out += "not detected: " + absent + "\n";
  std::snprintf(line, sizeof line,
                "Annex C read-outs: N (-1/2 line at 1 h) %s deg/sqrt(h), K (+1/2 line at 3 h) %s deg/h/sqrt(h), "
                "B (minimum / 0.664) %.6g deg/h\n",
                fit.N_slope_deg_rt_h ? RoundToSigma(*fit.N_slope_deg_rt_h, std::nullopt).value.c_str() : "no -1/2 region",
                fit.K_slope_deg_h_rt_h ? RoundToSigma(*fit.K_slope_deg_h_rt_h, std::nullopt).value.c_str()
                                       : "no +1/2 region",
                fit.B_floor_deg_h);
  out += line;
  return out;
}

}  // namespace gyrocal
