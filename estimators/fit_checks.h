// fit_checks.h: what a fitted campaign's residuals say against its own
// assumptions. A noise term may not grow to hide a misfit that sits at a few
// stations; a flicker level the residuals ask for may not exceed what the
// campaign's Allan station allows; a misfit far beyond the noise names its
// stations; a rotation sense the plan and the data disagree on is refused.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/plan.h"
#include "estimators/fit.h"

namespace gyrocal {

// A station's weight in a misfit: the fit again without it. Its deletion
// residual, sqrt(chi2 - chi2 without it), is in sigmas; least squares spreads
// one station's fault over its neighbours' residuals, which this does not.
struct StationInfluence {
  std::string id;
  double chi2_without = 0;
  int dof_without = 0;
  bool allan = false;  // an allan station: the plan's long still record
  double DeletionSigmas(double chi2) const { return std::sqrt(std::max(0.0, chi2 - chi2_without)); }
};

// The bins of every station but si: a fit without one station.
std::vector<Bin> BinsWithoutStation(const std::vector<Bin>& bins, int si);

// Whether chi2 lies beyond the 99.9% point of chi2(dof).
bool Chi2BeyondNoise(double chi2, int dof);

// The campaign fitted once without each station, the most influential
// first; empty unless the fit's chi2 lies beyond the noise (it costs a fit a
// station).
std::vector<StationInfluence> StationInfluences(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                                const Spec* nominal, double full_scale_deg_h, const FitOptions& options);

// The station that carries a fit's misfit when one does: without it, chi2
// is back inside the noise's 99.9% range. Empty otherwise, and for an allan
// station: the plan's longest still record is where a random walk or
// flicker shows first, and its own analysis gave the noise model that
// misses it (a clean walk's run was named a fault at its Allan station in a
// third of the triad's runs); the residual search tests that noise, and
// caps it at what the station allows.
std::string StationCarryingTheMisfit(const FitResult& fit, const std::vector<StationInfluence>& influences);

// How far beyond the noise a station must lie to be named a fault, not a
// chance excursion of a coloured noise: its deletion residual in sigmas of
// the noise the other stations show (their chi2/dof, when above 1). A
// Gauss-Markov or flicker excursion put one station (or a pair) 4 to 6.6
// sigma out with the rest white, in 3% of clean acceptance campaigns, and
// was named a fault; a table that slipped 0.1% at one station lies 70 sigma
// out.
inline constexpr double kFaultSigmas = 10.0;
bool BeyondTheOthersNoise(const FitResult& fit, const StationInfluence& station);

// The station behind an implausible fit (parameter k outside its grade's
// range): the one whose leaving out makes every parameter plausible, and
// whose output lies beyond kFaultSigmas of its bins' sigma off what the
// other stations' fit predicts. A fault one station carries that the model's
// terms absorb (a table 0.3% off at -300 deg/s fitted as eps_K_nl2 = -1126
// ppm by the nonlinearity pair, chi2 as the noise's) is named, not taken for
// a unit mistake. "A or B" when leaving out either does; empty when none
// does, or more than two.
std::string StationBehindImplausibleFit(const Plan& plan, const std::vector<Bin>& bins, int k, const Spec* nominal,
                                        double full_scale_deg_h, const FitOptions& options);

// "sf-50 (885 sigma), pos-north (12.1 sigma)": the n most influential
// stations with their deletion residuals; without influences (chi2 inside
// the noise), the n of largest |normalized residual|.
std::string WorstStationsText(const FitResult& fit, const std::vector<StationInfluence>& influences, size_t n = 3);

// A note on chi2/dof far from 1 (beyond its 99.9% range, or under 0.2):
// a "WARNING:" naming the worst stations, or that the noise model overstates
// the scatter. Empty when chi2/dof is as the noise model expects.
std::string Chi2Note(const FitResult& fit, const std::vector<StationInfluence>& influences);

// The sign check. With the plan's table rates and the data's output both
// negated (a table counting the other way with a negated output, or a plan
// written clockwise-positive), rate stations still agree and only the Earth
// rate's sign is wrong. The bins are fitted again as if both were reversed;
// when that fits decisively better the result is refused with a hint about
// the sign (Error). Returns a note when the plan holds IA at one attitude only
// and so cannot check the convention, else "".
std::string CheckRateSign(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit, const Spec* nominal,
                          double full_scale_deg_h, const FitOptions& options, const std::string& data_path);

}  // namespace gyrocal
