#include "report/noise_table.h"

#include <cstdio>

#include "calib/params.h"
#include "io/number.h"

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
    std::snprintf(line, sizeof line, "%-20s %14.5g %12.3g  %-16s %g .. %g\n", kNoise[k].key, t.value,
                  t.sigma.value_or(0), kNoise[k].unit, taus[0], taus[1]);
    out += line;
  }
  if (!absent.empty()) out += "not detected: " + absent + "\n";
  std::snprintf(line, sizeof line,
                "Annex C read-outs: N (-1/2 line at 1 h) %s deg/sqrt(h), K (+1/2 line at 3 h) %s deg/h/sqrt(h), "
                "B (minimum / 0.664) %.4g deg/h\n",
                fit.N_slope_deg_rt_h ? FormatDouble(*fit.N_slope_deg_rt_h).c_str() : "no -1/2 region",
                fit.K_slope_deg_h_rt_h ? FormatDouble(*fit.K_slope_deg_h_rt_h).c_str() : "no +1/2 region",
                fit.B_floor_deg_h);
  out += line;
  return out;
}

}  // namespace gyrocal
