// allan.h: the fully overlapping Allan deviation (IEEE 952 Annex C, Stable32
// conventions) with confidence intervals from the Greenhall-Riley equivalent
// degrees of freedom.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calib/samples.h"

namespace gyrocal {

struct AvarPoint {
  double tau_s = 0;
  double avar = 0;       // (rate unit)^2
  int64_t clusters = 0;  // terms in the overlapping sum
};

// The phase x is built by a cumulative sum of (rate - mean) * tau0, which keeps
// precision under a large bias; then for tau = m tau0
//   avar = sum_i (x[i+2m] - 2 x[i+m] + x[i])^2 / (2 tau^2 (N + 1 - 2m)).
// Returns avar = 0 and clusters = 0 when m is too large for the series.
AvarPoint OverlappingAvar(const std::vector<double>& rate, double tau0_s, int64_t m);

// Phase (integrated rate minus its mean) of a rate series: N + 1 points.
Samples PhaseFromRate(const std::vector<double>& rate, double tau0_s);
// The same written over the rates: RateToPhaseInPlace (calib/samples.h).
// Overlapping Allan variance at each m from the phase: the m split into
// `threads` groups of about equal work, each group one blocked pass over
// the phase (every m's sum in the order of a pass of its own).
std::vector<AvarPoint> OverlappingAvarFromPhase(SeriesView phase, double tau0_s,
                                                const std::vector<int64_t>& ms, int threads);
// Non-overlapping Allan variance (for the NBS14 reference values).
AvarPoint NonOverlappingAvar(const std::vector<double>& rate, double tau0_s, int64_t m);

// Averaging factors: octave (1, 2, 4, ...), decade (1, 2, 5, 10, 20, ...),
// all (every m; capped at max_all, with *capped set when the cap applied),
// or the m nearest to the given taus. Spaced sets stop at m = (N - 1) / 2 (two terms).
enum class TauSpacing { kOctave, kDecade, kAll, kList };
std::vector<int64_t> AveragingFactors(TauSpacing spacing, int64_t n, double tau0_s,
                                      const std::vector<double>& taus_s, int64_t max_all, bool* capped);

// Power-law noise type at averaging factor m, by the lag-1 autocorrelation
// method (Riley and Greenhall 2004) on the rate averaged in blocks of m (taken
// from the phase) with a line removed: alpha = 2 white PM (quantization), 1
// flicker PM, 0 white FM (angle random walk), -1 flicker FM (bias
// instability), -2 random walk FM (rate random walk). Returns false when
// fewer than 100 blocks remain (the method's minimum is 30, but below 100 it
// often names a neighbouring type).
bool IdentifyNoise(SeriesView phase, double tau0_s, int64_t m, int* alpha);

// Greenhall-Riley equivalent degrees of freedom of the overlapping Allan
// variance (d = 2, F = m, S = m) for noise alpha, factor m and N phase points.
double GreenhallEdf(int alpha, int64_t m, int64_t n_phase);

struct AdevPoint {
  double tau_s = 0;
  int64_t m = 0;
  double adev = 0, adev_lo = 0, adev_hi = 0;  // 68% interval
  int64_t clusters = 0;
  double edf = 0;
  int alpha = 0;  // noise type used for the edf
};

// The point's upper bound at coverage factor k: the deviation whose chi-square
// tail (edf degrees of freedom) below the estimate is Phi(-k), one-sided, as
// adev_hi is at k = 1. Acceptance at coverage_k = 2 judges an undetermined
// term on the bound at k = 2 (no bound without an edf: 0).
double AdevUpperAtK(const AdevPoint& p, double k);

// The whole analysis from the phase (PhaseFromRate) of a series sampled every
// tau0: Allan deviation at the factors ms with 68% bounds (chi-square with the
// Greenhall-Riley edf of the noise identified at each tau; the type is
// identified at factors at least twice apart, and a factor between them or
// too long to identify takes the type of the identified one below it. An
// identified type whose Allan slope (-alpha - 1) lies more than 1 from the
// curve's through the neighbouring taus, where the edf there is 200 or more,
// takes the slope's type instead).
// Points with no term are left out.
std::vector<AdevPoint> AllanDeviation(SeriesView phase, double tau0_s,
                                      const std::vector<int64_t>& ms, int threads);

}  // namespace gyrocal
