// fitted_taus.cpp: the taus of an Allan curve the noise terms are fitted to
// (fitted_taus.h): the octaves kept, the leading bend, the sensor filter's
// region and the points below the model chosen without them.
#include "estimators/fitted_taus.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>

#include "estimators/term_selector.h"

namespace gyrocal::noise_fit_detail {

namespace {

// The points the fit uses, by tau: finite and positive, each tau at least
// twice the one before. Denser taus (--taus all, a list) are thinned to
// that: neighbours closer than that are so nearly the same estimate that
// their correlation matrix is near singular, and a small misfit of the model
// would be read as information. Octave and decade (1, 2, 5) sets are kept
// whole. (A list of taus may come in any order.)
std::vector<AdevPoint> FitPoints(const std::vector<AdevPoint>& adev) {
  std::vector<AdevPoint> by_tau = adev;
  std::stable_sort(by_tau.begin(), by_tau.end(), [](const AdevPoint& a, const AdevPoint& b) { return a.tau_s < b.tau_s; });
  std::vector<AdevPoint> pts;
  for (const auto& p : by_tau)
    if (p.adev > 0 && std::isfinite(p.adev) && p.edf > 0 && (pts.empty() || p.tau_s >= 1.999 * pts.back().tau_s) &&
        pts.size() < kMaxFitPoints)
      pts.push_back(p);
  return pts;
}

// ln of a point's deviation, and its standard deviation (sqrt(1/(2 edf)):
// half that of ln avar).
double LnSd(const AdevPoint& p) { return std::sqrt(0.5 / p.edf); }

// The sensor-filter region (NoiseFitOptions): whether the shortest point
// (sorted by tau) lies below the white line through the next three (the
// filter is there), and how many of the shortest lie more than
// kFilterCutLn below it (left out). Past those, the filter's mark is
// fitted (FilterDeficit), which holds to a few 0.1% for a first-order
// low-pass there and exactly for a moving average.
constexpr double kFilterCutLn = 0.05;
struct FilterRegion {
  bool detected = false;
  size_t cut = 0;
};
FilterRegion FindFilterRegion(const std::vector<AdevPoint>& pts) {
  FilterRegion region;
  size_t s = 0;
  double previous = -INFINITY;  // no gap before the first point
  bool fading = false;
  while (s + 4 <= pts.size() && s < pts.size() / 2) {
    // ln N of the line: edf-weighted mean of ln(adev sqrt(tau)) over s+1..s+3.
    double sum = 0, weight = 0;
    for (size_t i = s + 1; i <= s + 3; ++i) {
      sum += pts[i].edf * std::log(pts[i].adev * std::sqrt(pts[i].tau_s));
      weight += pts[i].edf;
    }
    const double line = sum / weight - 0.5 * std::log(pts[s].tau_s);
    const double below = line - std::log(pts[s].adev);
    if (!(below > std::max(3.0 * LnSd(pts[s]), 0.03))) break;
    // Once a filter's mark fades with tau (after the first octaves, where
    // the line above is filtered too), a gap that stops shrinking is the
    // line lifted by flicker above it, not the filter.
    if (fading && below > 0.9 * previous) break;
    fading = fading || below < previous;
    previous = below;
    region.detected = true;
    if (below > kFilterCutLn) region.cut = s + 1;
    ++s;
  }
  return region;
}

// The leading points before a wrong-way bend. The log-log slope of any sum
// of power-law terms never falls as tau grows (ln of a sum of exponentials
// in ln tau is convex), so where the slope between the first octaves drops
// by more than kBendSlope (and three of its standard deviations), those
// taus carry something no term describes: duplicated or held samples, a
// decimating filter's corner (flat from tau0 to 2 tau0, then slope -1). The
// points up to the bend's corner are left out. Only among the first four
// octaves: later, a Gauss-Markov bump bends the curve the same way.
constexpr double kBendSlope = 0.3;
size_t LeadingBendCut(const std::vector<AdevPoint>& pts) {
  size_t cut = 0;
  for (size_t i = 1; i + 1 < pts.size() && i <= 3 && i + 1 < pts.size() / 2; ++i) {
    const double o1 = std::log(pts[i].tau_s / pts[i - 1].tau_s), o2 = std::log(pts[i + 1].tau_s / pts[i].tau_s);
    const double before = std::log(pts[i].adev / pts[i - 1].adev) / o1;
    const double after = std::log(pts[i + 1].adev / pts[i].adev) / o2;
    const double sd = std::sqrt(std::pow(LnSd(pts[i - 1]) / o1, 2) + std::pow(LnSd(pts[i]) * (1 / o1 + 1 / o2), 2) +
                                std::pow(LnSd(pts[i + 1]) / o2, 2));
    if (before - after > std::max(kBendSlope, 3.0 * sd)) cut = i + 1;
  }
  return cut;
}

}  // namespace

std::vector<AdevPoint> FittedPoints(const std::vector<AdevPoint>& adev, const NoiseFitOptions& options,
                                    std::string* why, bool* model_filter) {
  std::vector<AdevPoint> pts = FitPoints(adev);
  size_t cut = 0;
  char text[400];
  if (options.tau_min_s) {
    while (cut < pts.size() && pts[cut].tau_s < *options.tau_min_s * (1 - 1e-9)) ++cut;
    if (cut) std::snprintf(text, sizeof text, "taus below %g s left out (--tau-min)", *options.tau_min_s);
  } else if (options.detect_bandwidth) {
    const size_t bend = LeadingBendCut(pts);
    const std::vector<AdevPoint> rest(pts.begin() + static_cast<std::ptrdiff_t>(bend), pts.end());
    const FilterRegion region = FindFilterRegion(rest);
    cut = bend + region.cut;
    *model_filter = region.detected;
    if (region.cut)
      std::snprintf(text, sizeof text,
                    "taus up to %g s left out: %smore than 5%% below the white-noise line of the octaves above them "
                    "(the sensor's own low-pass filtering or decimation; --tau-min overrides)",
                    pts[cut - 1].tau_s, bend ? "the curve bends there as no sum of noise terms can, then " : "");
    else if (bend)
      std::snprintf(text, sizeof text,
                    "taus up to %g s left out: the curve bends there as no sum of noise terms can (its slope falls: "
                    "duplicated or held samples, or a decimating filter; --tau-min overrides)",
                    pts[cut - 1].tau_s);
  }
  if (cut) *why = text;
  pts.erase(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(cut));
  return pts;
}


Fit DropFilteredPoints(double rate_to_deg_h, bool model_filter, Fit best, Eigen::MatrixXd rho,
                       std::vector<AdevPoint>* pts, NoiseFitResult* out) {
  for (int drop = 0; drop < 2 && pts->size() > 6; ++drop) {
    // Judged by the model of the points above it, which it did not pull. A
    // point above the model it pulled would lie higher still over the
    // model without it: no need to fit that one.
    const AdevPoint first = pts->front();
    if (std::log(first.adev * rate_to_deg_h) >= 0.5 * std::log(ModelAvar(best, first.tau_s))) break;
    const std::vector<AdevPoint> rest(pts->begin() + 1, pts->end());
    const Eigen::MatrixXd seed = rho.bottomRightCorner(rho.rows() - 1, rho.cols() - 1);
    TermSelector selector(rest, rate_to_deg_h, model_filter, &seed);
    const Fit without = selector.Choose();
    const double below = 0.5 * std::log(ModelAvar(without, first.tau_s)) - std::log(first.adev * rate_to_deg_h);
    if (!(below > std::max(3.0 * LnSd(first), 0.01))) break;
    *pts = rest;
    best = without;
    rho = selector.Correlation();
    out->alternative = selector.ChoiceNote(without);
    char text[240];
    std::snprintf(text, sizeof text,
                  "taus up to %g s left out: below the white-noise line of the octaves above them or below the "
                  "fitted model (the sensor's own low-pass filtering or decimation; --tau-min overrides)",
                  first.tau_s);
    out->excluded_why = text;
  }
  out->points = static_cast<int>(pts->size());
  out->fitted_tau_range_s = {pts->front().tau_s, pts->back().tau_s};
  return best;
}

}  // namespace gyrocal::noise_fit_detail
