// allan_read_outs.cpp: the Annex C read-outs of an Allan curve and each
// term's upper bound (allan_read_outs.h).
#include "estimators/allan_read_outs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>

#include "calib/noise.h"
#include "calib/params.h"

namespace gyrocal::noise_fit_detail {

namespace {

// The Annex C slope line of `target` (-1/2 for N, +1/2 for K): the longest
// run of consecutive points whose local slopes (point to next point) all lie
// within kSlopeTolerance of it, at least one octave; its level is the
// edf-weighted mean of ln(adev tau^-target) over the run, with the standard
// deviation of that mean under the points' correlation rho (each ln adev of
// standard deviation sqrt(1/(2 edf))).
constexpr double kSlopeTolerance = 0.15;
struct SlopeLine {
  double level = 0, ln_sigma = 0;  // ln of adev tau^-target, deg/h units
  std::array<double, 2> taus_s{};
};
std::optional<SlopeLine> ReadSlopeLine(const std::vector<AdevPoint>& pts, double rate_to_deg_h, double target,
                                       const Eigen::MatrixXd& rho) {
  auto near = [&](size_t i) {
    const double s = std::log(pts[i + 1].adev / pts[i].adev) / std::log(pts[i + 1].tau_s / pts[i].tau_s);
    return std::isfinite(s) && std::abs(s - target) < kSlopeTolerance;
  };
  size_t best_begin = 0, best_len = 0;
  for (size_t i = 0; i + 1 < pts.size();) {
    if (!near(i)) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < pts.size() && near(j)) ++j;  // points i..j
    if (j - i > best_len) {
      best_begin = i;
      best_len = j - i;
    }
    i = j;
  }
  if (best_len == 0) return std::nullopt;
  SlopeLine line;
  double sum = 0, edf = 0;
  for (size_t i = best_begin; i <= best_begin + best_len; ++i) {
    sum += pts[i].edf * std::log(pts[i].adev * rate_to_deg_h * std::pow(pts[i].tau_s, -target));
    edf += pts[i].edf;
  }
  line.level = sum / edf;
  double var = 0;
  for (size_t i = best_begin; i <= best_begin + best_len; ++i)
    for (size_t j = best_begin; j <= best_begin + best_len; ++j)
      var += pts[i].edf * pts[j].edf * rho(static_cast<int>(i), static_cast<int>(j)) * std::sqrt(0.25 / (pts[i].edf * pts[j].edf));
  line.ln_sigma = std::sqrt(var) / edf;
  line.taus_s = {pts[best_begin].tau_s, pts[best_begin + best_len].tau_s};
  return line;
}

}  // namespace

void AnnexCReadOuts(const std::vector<AdevPoint>& pts, double rate_to_deg_h, const Eigen::MatrixXd& rho,
                    NoiseFitResult* out) {
  // B from a flat Allan deviation (deg/h): Annex C's adev / 0.664, by the
  // flicker floor's own formula (calib/noise.h).
  const auto b_of_flat = [](double adev_deg_h) { return TermValueFromAvarCoefficient(kB_deg_h, adev_deg_h * adev_deg_h); };
  out->B_floor_deg_h = INFINITY;
  for (const AdevPoint& p : pts) {
    const double b = b_of_flat(p.adev * rate_to_deg_h);
    if (b < out->B_floor_deg_h) {
      out->B_upper_bound_deg_h = b_of_flat(p.adev_hi * rate_to_deg_h);
      const double hi_k2 = AdevUpperAtK(p, 2.0);
      out->B_upper_bound_k2_deg_h = hi_k2 > 0 ? std::optional<double>(b_of_flat(hi_k2 * rate_to_deg_h)) : std::nullopt;
    }
    out->B_floor_deg_h = std::min(out->B_floor_deg_h, b);
  }
  // The line's level, squared, is the term's Allan-variance coefficient; the
  // value goes as the level, so its relative sigma is the level's.
  if (const auto n = ReadSlopeLine(pts, rate_to_deg_h, -0.5, rho)) {
    out->N_slope_deg_rt_h = TermValueFromAvarCoefficient(kN_deg_rt_h, std::exp(2.0 * n->level));
    out->N_slope_sigma = *out->N_slope_deg_rt_h * n->ln_sigma;
    out->N_slope_taus_s = n->taus_s;
  }
  if (const auto k = ReadSlopeLine(pts, rate_to_deg_h, 0.5, rho)) {
    out->K_slope_deg_h_rt_h = TermValueFromAvarCoefficient(kK_deg_h_rt_h, std::exp(2.0 * k->level));
    out->K_slope_sigma = *out->K_slope_deg_h_rt_h * k->ln_sigma;
    out->K_slope_taus_s = k->taus_s;
  }
}


void UpperBounds(const std::vector<AdevPoint>& pts, double rate_to_deg_h, NoiseFitResult* out) {
  for (int k = 0; k < kPowerLawTerms; ++k) {
    const NoiseIndex term = static_cast<NoiseIndex>(k);
    bool every_k2 = true;
    for (const AdevPoint& p : pts) {
      // The white term's line bends under a fitted sensor filter (FilterDeficit).
      const double bend = term == kN_deg_rt_h && out->filter_T_s ? 1.0 - *out->filter_T_s / p.tau_s : 1.0;
      auto value = [&](double adev) {
        const double hi = adev * rate_to_deg_h;
        return TermValueFromAvarCoefficient(term, hi * hi / std::pow(p.tau_s, AvarTauPower(term)) / bend);
      };
      const double v = value(p.adev_hi);
      if (!out->upper_bounds[k] || v < *out->upper_bounds[k]) out->upper_bounds[k] = v;
      const double hi_k2 = AdevUpperAtK(p, 2.0);
      every_k2 = every_k2 && hi_k2 > 0;
      if (hi_k2 > 0 && (!out->upper_bounds_k2[k] || value(hi_k2) < *out->upper_bounds_k2[k]))
        out->upper_bounds_k2[k] = value(hi_k2);
    }
    if (!every_k2) out->upper_bounds_k2[k].reset();  // a point without an edf: no bound at k = 2
  }
}

}  // namespace gyrocal::noise_fit_detail
