// term_selection.h: the test that decides which optional terms the data
// show (see calib/params.h for core and optional terms).
//
// Backward elimination. The fit first estimates every optional term the
// plan determines. Of those, the one with the smallest
//   z^2 = (value / sigma)^2
// is dropped when z^2 is below the 99% point of chi-square with one degree
// of freedom, and the fit is repeated without it; this goes on until every
// remaining term passes. The null is the gyro without the term: a dropped
// term is held at 0, with or without a nominal (a nominal's value is where
// the fit starts, never what the data are tested against, or a term the
// data show at its nominal would be dropped and replaced by it). sigma is
// its 1-sigma in that fit, inflated by the misfit when there is one. For a
// model linear in its parameters
// near the solution, as this one is, z^2 is the likelihood-ratio statistic
// of the two nested models (the increase of chi^2 when the term is held).
// A term the gyro does not have is kept with probability 1% (the false-alarm
// rate, per term); bench/term_selection measures it and the power.
#pragma once

#include <cmath>

namespace gyrocal {

inline constexpr double kTermTestFalseAlarm = 0.01;
inline constexpr double kTermTestChi2 = 6.634896601021214;  // chi-square(1) quantile at 0.99

// A 95% bound on |term| from a fit that estimated it: the larger end of its
// two-sided 95% interval.
inline double Bound95(double value, double sigma) { return std::abs(value) + 1.959963984540054 * sigma; }

}  // namespace gyrocal
