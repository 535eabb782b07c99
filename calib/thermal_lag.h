// thermal_lag.h: the gyro's own temperature as the first-order lag of the
// chamber's (the one home of the filter: simulation, the fit's bins and
// compensation call it).
//
//   dT_gyro/dt = (T_chamber - T_gyro) / thermal_lag_s
//
// The chamber's temperature is taken as linear between the points given
// (samples, or the ends of a bin's temperature line), and over each such
// piece the filter is solved exactly:
//
//   T_gyro(t) = u0 + r t - r tau + (x0 - u0 + r tau) exp(-t / tau)
//
// with u0 and r the piece's start and slope and x0 the gyro's temperature
// at its start. So the bins' filter has no step-size error of its own: what
// it leaves out is the chamber's curvature within a bin. The gyro starts
// settled at the chamber's first temperature. thermal_lag_s = 0 is no lag.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "calib/observations.h"

namespace gyrocal {

// The gyro's temperature over one linear piece of the chamber's: its mean
// and RMS about the mean over the piece, its mean slope and its end value.
struct LagPiece {
  double mean_C = 0, rms_C = 0, dTdt_C_per_min = 0, end_C = 0;
};

// Over duration_s from the gyro at x0_C, the chamber at u0_C moving at
// rate_C_per_s (exact; tau_s <= 0: the gyro is the chamber).
inline LagPiece LaggedPiece(double x0_C, double u0_C, double rate_C_per_s, double duration_s, double tau_s) {
  const double r = rate_C_per_s, D = duration_s;
  LagPiece p;
  if (!(tau_s > 0) || !(D > 0)) {
    p.end_C = u0_C + r * D;
    p.mean_C = u0_C + 0.5 * r * D;
    p.rms_C = std::abs(r) * D / std::sqrt(12.0);
    p.dTdt_C_per_min = 60.0 * r;
    if (!(D > 0)) p.end_C = tau_s > 0 ? x0_C : u0_C;
    return p;
  }
  const double tau = tau_s, q = D / tau;
  const double C = x0_C - u0_C + r * tau;  // the transient's amplitude
  const double one_minus_e = -std::expm1(-q), one_minus_e2 = -std::expm1(-2 * q);
  const double phi1 = one_minus_e / q;             // mean of exp(-t/tau)
  const double phi2 = one_minus_e2 / (2 * q);      // mean of exp(-2t/tau)
  const double psi = tau * (one_minus_e - q * std::exp(-q)) / q;  // mean of t exp(-t/tau)
  // Moments of y = T_gyro - u0 = r (t - tau) + C exp(-t/tau) over [0, D].
  const double m1 = r * (0.5 * D - tau) + C * phi1;
  const double m_tt = D * D / 3 - tau * D + tau * tau;  // mean of (t - tau)^2
  const double m2 = r * r * m_tt + 2 * r * C * (psi - tau * phi1) + C * C * phi2;
  p.mean_C = u0_C + m1;
  p.rms_C = std::sqrt(std::max(0.0, m2 - m1 * m1));
  p.end_C = u0_C + r * (D - tau) + C * std::exp(-q);
  p.dTdt_C_per_min = 60.0 * (p.end_C - x0_C) / D;
  return p;
}

// The gyro's temperature sample by sample from the chamber's (simulation,
// compensation): the chamber linear between successive samples.
class ThermalLagFilter {
 public:
  explicit ThermalLagFilter(double tau_s) : tau_s_(tau_s) {}
  // The gyro's temperature at time t_s, the chamber at chamber_C.
  double Next_C(double t_s, double chamber_C) {
    if (!started_) {
      started_ = true;
      x_ = chamber_C;
    } else if (t_s > t_) {
      x_ = LaggedPiece(x_, u_, (chamber_C - u_) / (t_s - t_), t_s - t_, tau_s_).end_C;
    }
    t_ = t_s;
    u_ = chamber_C;
    return x_;
  }

 private:
  double tau_s_;
  bool started_ = false;
  double x_ = 0, t_ = 0, u_ = 0;
};

// A temperature line over a run of samples: its first sample's time, its
// length (samples / rate), its mean and slope.
struct TempLine {
  double t_start_s = 0, duration_s = 0, mean_C = 0, dTdt_C_per_min = 0;
  int64_t samples = 0;
};

// The gyro's temperature over each of n chamber lines, given in time order:
// each line spans its samples (half a sample either side of the first and
// last), and between lines (settling, gaps) the chamber is taken as linear
// from one line's end to the next one's start. The gyro starts settled at
// the chamber's first temperature.
inline void LaggedLines(const TempLine* lines, size_t n, double tau_s, LagPiece* out) {
  bool started = false;
  double x = 0, t_end = 0, u_end = 0;
  for (size_t i = 0; i < n; ++i) {
    const TempLine& c = lines[i];
    const double D = c.duration_s, dt = c.samples > 0 ? D / c.samples : 0.0;
    const double r = c.dTdt_C_per_min / 60.0;
    const double t0 = c.t_start_s - 0.5 * dt, u0 = c.mean_C - 0.5 * r * D;
    if (!started) {
      started = true;
      x = u0;
    } else if (t0 > t_end) {
      x = LaggedPiece(x, u_end, (u0 - u_end) / (t0 - t_end), t0 - t_end, tau_s).end_C;
    }
    out[i] = LaggedPiece(x, u0, r, D, tau_s);
    x = out[i].end_C;
    t_end = t0 + D;
    u_end = u0 + r * D;
  }
}

// The bins with their temperature lines (the chamber's) replaced by the
// gyro's through the lag (LaggedLines, over the bins in time order).
// No lag (tau_s <= 0) gives the bins as they are.
inline std::vector<Bin> LaggedBins(const std::vector<Bin>& chamber_bins, double tau_s) {
  std::vector<Bin> out = chamber_bins;
  if (!(tau_s > 0)) return out;
  std::vector<size_t> order(out.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return chamber_bins[a].t_start_s < chamber_bins[b].t_start_s; });
  std::vector<TempLine> lines(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const Bin& c = chamber_bins[order[k]];
    lines[k] = {c.t_start_s, c.duration_s, c.temp_mean_C, c.dTdt_C_per_min, c.samples};
  }
  std::vector<LagPiece> gyro(order.size());
  LaggedLines(lines.data(), lines.size(), tau_s, gyro.data());
  for (size_t k = 0; k < order.size(); ++k) {
    Bin& g = out[order[k]];
    g.temp_mean_C = gyro[k].mean_C;
    g.temp_spread_C = gyro[k].rms_C;
    g.dTdt_C_per_min = gyro[k].dTdt_C_per_min;
  }
  return out;
}

}  // namespace gyrocal
