#include "estimators/fit_checks.h"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/plausibility.h"
#include "calib/triad.h"
#include "calib/units.h"
#include "estimators/residuals.h"

namespace gyrocal {

namespace {

// The mirrored fit must lower chi2 fourfold and by 25 (five sigma of a
// likelihood ratio) to call the sign convention reversed.
constexpr double kSignRatio = 4.0, kSignGain = 25.0;

std::vector<const StationResidual*> ByAbsResidual(const std::vector<StationResidual>& stations) {
  std::vector<const StationResidual*> order;
  for (const StationResidual& s : stations) order.push_back(&s);
  std::sort(order.begin(), order.end(),
            [](const auto* a, const auto* b) { return std::abs(a->normalized) > std::abs(b->normalized); });
  return order;
}

// The bins as they would be with the table's rates and the output both
// reversed: the output negated, and the table's share of the case rate
// turned the other way (the Earth rate's share stays).
std::vector<Bin> MirroredBins(const Plan& plan, const std::vector<Bin>& bins) {
  std::vector<Bin> out = bins;
  for (Bin& b : out) {
    const Station& st = plan.stations[b.station];
    const double rate_deg_s = b.table_rate_deg_s.value_or(st.table_rate_deg_s);
    b.mean_output_deg_h = -b.mean_output_deg_h;
    b.omega_RA_deg_h -= 2.0 * units::DegSToDegH(rate_deg_s) * StationKinematics(plan, st).TableAxis_RA();
  }
  return out;
}

// The spread, over the bins, of the Earth rate's share of the case rate
// along IRA: zero when the plan holds IA at one attitude to it.
double EarthProjectionSpread_deg_h(const Plan& plan, const std::vector<Bin>& bins) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Bin& b : bins) {
    const Station& st = plan.stations[b.station];
    const double rate_deg_s = b.table_rate_deg_s.value_or(st.table_rate_deg_s);
    const double earth = b.omega_RA_deg_h.z() - units::DegSToDegH(rate_deg_s) * StationKinematics(plan, st).TableAxis_RA().z();
    lo = std::min(lo, earth);
    hi = std::max(hi, earth);
  }
  return bins.empty() ? 0.0 : hi - lo;
}

}  // namespace

std::vector<Bin> BinsWithoutStation(const std::vector<Bin>& bins, int si) {
  std::vector<Bin> kept;
  for (const Bin& b : bins)
    if (b.station != si) kept.push_back(b);
  return kept;
}

bool Chi2BeyondNoise(double chi2, int dof) {
  return dof >= 1 && chi2 > boost::math::quantile(boost::math::chi_squared(dof), 0.999);
}

std::vector<StationInfluence> StationInfluences(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                                const Spec* nominal, double full_scale_deg_h, const FitOptions& options) {
  std::vector<StationInfluence> out;
  if (!Chi2BeyondNoise(fit.chi2, fit.dof)) return out;
  for (size_t si = 0; si < plan.stations.size(); ++si) {
    const std::vector<Bin> kept = BinsWithoutStation(bins, static_cast<int>(si));
    if (kept.size() == bins.size()) continue;
    const FitResult without = FitBins(plan, kept, nominal, plan.T_ref_C, full_scale_deg_h, options);
    if (!without.converged) continue;
    out.push_back({plan.stations[si].id, without.chi2, without.dof, plan.stations[si].allan});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.chi2_without < b.chi2_without; });
  return out;
}

namespace {

// Whether every determined parameter of a fit is plausible for the grade.
bool FitIsPlausible(const FitResult& fit, Grade grade) {
  std::array<double, kParams.size()> values{}, sigmas{};
  std::array<bool, kParams.size()> determined{};
  for (int k = 0; k < kNumParams; ++k) {
    values[k] = FileValue(fit.blocks, k);
    determined[k] = fit.id.is_determined[k] && fit.sigma[k].has_value();
    sigmas[k] = fit.sigma[k].value_or(0.0);
  }
  return !ImplausibleParameter(values, determined, grade, &sigmas);
}

// How station si's output lies off a fit without it: the weighted means of
// its bins' offsets and of the fit's prediction (deg/h), and the offset over
// its bins' combined white sigma (scaled by the others' chi2/dof where that
// exceeds 1).
struct StationOffset {
  double offset_deg_h = 0, predicted_deg_h = 0, sigmas = 0;
};
StationOffset OffsetFromTheOthers(const Plan& plan, const std::vector<Bin>& bins, int si, const FitResult& without,
                                  double full_scale_deg_h) {
  double sum = 0, predicted = 0, weight = 0;
  for (const Bin& b : bins) {
    const double var_deg_h2 = b.sample_var_deg_h2 / (b.duration_s * plan.sample_rate_hz);
    if (b.station != si || !(var_deg_h2 > 0)) continue;
    const double w = 1.0 / var_deg_h2;
    const double p = PredictBin_deg_h(without.blocks.sf, without.blocks.bias, without.blocks.mis, b, plan.T_ref_C,
                                      full_scale_deg_h);
    sum += w * (b.mean_output_deg_h - p);
    predicted += w * p;
    weight += w;
  }
  if (!(weight > 0)) return {};
  const double scale = without.dof > 0 ? std::sqrt(std::max(1.0, without.chi2 / without.dof)) : 1.0;
  return {sum / weight, predicted / weight, sum / std::sqrt(weight) / scale};
}

struct Culprit {
  int station = -1;
  FitResult without;
  StationOffset off;
};

}  // namespace

std::string StationBehindImplausibleFit(const Plan& plan, const std::vector<Bin>& bins, int k, const Spec* nominal,
                                        double full_scale_deg_h, const FitOptions& options) {
  std::vector<Culprit> found;
  for (size_t si = 0; si < plan.stations.size() && found.size() <= 2; ++si) {
    if (plan.stations[si].allan) continue;
    const std::vector<Bin> kept = BinsWithoutStation(bins, static_cast<int>(si));
    if (kept.size() == bins.size() || kept.empty()) continue;
    Culprit c{static_cast<int>(si), FitBins(plan, kept, nominal, plan.T_ref_C, full_scale_deg_h, options), {}};
    if (!c.without.converged || !FitIsPlausible(c.without, plan.grade)) continue;
    c.off = OffsetFromTheOthers(plan, bins, c.station, c.without, full_scale_deg_h);
    if (!(std::abs(c.off.sigmas) > kFaultSigmas)) continue;
    found.push_back(std::move(c));
  }
  if (found.empty() || found.size() > 2) return "";
  const Culprit& c = found.front();
  const Station& st = plan.stations[c.station];
  const std::string key = ParamKeys{plan.triad_axis}.KeyOf(k);
  const std::string id = found.size() == 2 ? st.id + " or " + plan.stations[found[1].station].id : st.id;
  std::string without = "not shown";
  if (c.without.id.is_determined[k] && c.without.sigma[k])
    without = MessageNumber(FileValue(c.without.blocks, k)) + " +/- " + MessageNumber(*c.without.sigma[k]) + " " +
              kParams[k].unit;
  char off[160];
  std::snprintf(off, sizeof off, "%.4g deg/h off what the other stations predict (%.5g times their %.5g deg/h)",
                c.off.offset_deg_h, (c.off.predicted_deg_h + c.off.offset_deg_h) / c.off.predicted_deg_h,
                c.off.predicted_deg_h);
  return "the implausible " + key + " rests on station " + id + ": without " +
         (found.size() == 2 ? "either" : "it") + " the fit is plausible (" + key + " " + without + "), and " +
         st.id + "'s output lies " + off + ": a fault at that station (a table rate off, a station that slipped "
         "or is mislabelled), not the gyro; log it again, or leave it out (--exclude " + st.id + ")";
}

bool BeyondTheOthersNoise(const FitResult& fit, const StationInfluence& station) {
  if (station.dof_without < 1) return false;
  const double others = std::sqrt(std::max(1.0, station.chi2_without / station.dof_without));
  return station.DeletionSigmas(fit.chi2) > kFaultSigmas * others;
}

std::string StationCarryingTheMisfit(const FitResult& fit, const std::vector<StationInfluence>& influences) {
  if (influences.empty() || influences.front().allan ||
      Chi2BeyondNoise(influences.front().chi2_without, influences.front().dof_without) ||
      !BeyondTheOthersNoise(fit, influences.front()))
    return "";
  // A fault sits at one station; when leaving out another station also
  // brings chi2 back, the misfit is spread (a random walk shows most in the
  // longest stations), not one station's.
  if (influences.size() > 1 && !Chi2BeyondNoise(influences[1].chi2_without, influences[1].dof_without)) return "";
  return influences.front().id;
}

std::string WorstStationsText(const FitResult& fit, const std::vector<StationInfluence>& influences, size_t n) {
  std::string out;
  char text[96];
  if (!influences.empty()) {
    for (size_t i = 0; i < std::min(n, influences.size()); ++i) {
      std::snprintf(text, sizeof text, "%s%s (%.3g sigma)", i ? ", " : "", influences[i].id.c_str(),
                    influences[i].DeletionSigmas(fit.chi2));
      out += text;
    }
    return out + " (deletion residuals: what each station alone adds to chi2, in sigmas)";
  }
  const auto order = ByAbsResidual(fit.stations);
  for (size_t i = 0; i < std::min(n, order.size()); ++i) {
    std::snprintf(text, sizeof text, "%s%s (%+.1f sigma)", i ? ", " : "", order[i]->id.c_str(), order[i]->normalized);
    out += text;
  }
  return out + " (residual / its 1-sigma)";
}

std::string Chi2Note(const FitResult& fit, const std::vector<StationInfluence>& influences) {
  if (fit.dof < 1) return "";
  const double per_dof = fit.chi2 / fit.dof;
  char text[200];
  if (Chi2BeyondNoise(fit.chi2, fit.dof)) {
    std::snprintf(text, sizeof text, "WARNING: chi2/dof %.3g: the model misses the data beyond its noise", per_dof);
    std::string note = text;
    const std::string carrier = StationCarryingTheMisfit(fit, influences);
    if (!carrier.empty()) {
      const StationInfluence& c = influences.front();
      std::snprintf(text, sizeof text, "; the misfit sits at station %s: without it chi2/dof is %.3g", carrier.c_str(),
                    c.dof_without > 0 ? c.chi2_without / c.dof_without : 0.0);
      note += text;
    }
    return note + "; the worst stations: " + WorstStationsText(fit, influences);
  }
  // Too small a chi2 by the same 0.1% of chi2(dof), at its lower end: a
  // fixed 0.2 per dof fired on 4% of white five-dof fits.
  if (fit.dof >= 5 && fit.chi2 < boost::math::quantile(boost::math::chi_squared(fit.dof), 0.001)) {
    std::snprintf(text, sizeof text, "WARNING: chi2/dof %.3g: the noise model overstates the bins' scatter, so the "
                  "sigmas are pessimistic; look at the noise source (its outliers, its misfit)", per_dof);
    return text;
  }
  return "";
}

std::string CheckRateSign(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit, const Spec* nominal,
                          double full_scale_deg_h, const FitOptions& options, const std::string& data_path) {
  if (EarthProjectionSpread_deg_h(plan, bins) < 0.05 * units::kEarthRate_deg_h)
    return "this plan holds IA at one attitude to the Earth rate, so it does not check the rate sign convention: a "
           "table counting the other way with a negated output would fit as well, the bias off by twice the Earth "
           "rate along IA";
  if (fit.dof < 1 || fit.chi2 < 2.0 * fit.dof) return "";
  const FitResult mirrored = FitBins(plan, MirroredBins(plan, bins), nominal, plan.T_ref_C, full_scale_deg_h, options);
  if (!mirrored.converged || mirrored.chi2 * kSignRatio > fit.chi2 || fit.chi2 - mirrored.chi2 < kSignGain) return "";
  bool turning = false;  // a plan of static positions has no table to count the other way
  for (const Station& st : plan.stations) turning = turning || st.table_rate_deg_s != 0;
  char text[400];
  std::snprintf(text, sizeof text, "the data fit far better with the rotation sense reversed (chi2 %.4g against %.4g): ",
                mirrored.chi2, fit.chi2);
  throw Error(data_path, 0,
              GyroOf(plan) + text +
                  (turning ? "the plan's rate sign convention and the output's disagree (a table counting the other "
                             "way, or the output negated, or a plan written clockwise-positive); check the sign of the "
                             "plan's table_rate_deg_s and of the output; nothing written"
                           : "the output reads the Earth rate negated: a gyro counting the other way, or its column "
                             "negated; import it with a - before its source name in --columns; nothing written"));
}

}  // namespace gyrocal
