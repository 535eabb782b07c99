#include "estimators/campaign.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "calib/error.h"
#include "calib/plausibility.h"
#include "calib/progress_hook.h"
#include "calib/triad.h"
#include "calib/units.h"
#include "estimators/allan_analysis.h"
#include "estimators/data_faults.h"
#include "estimators/equipment_budget.h"
#include "estimators/fit_checks.h"
#include "estimators/noise_fit.h"
#include "estimators/noise_likelihood.h"
#include "estimators/sensor_lag.h"
#include "estimators/thermal_lag_fit.h"

namespace gyrocal {

namespace {

// The residuals' flicker contradicts the Allan station's beyond this
// multiple of what the station allows.
constexpr double kFlickerContradiction = 3.0;

// Noise terms from the longest `allan: true` station of the run.
// The same analysis as `gyrocal allan` (allan_analysis.h), with the fit's
// outlier clip.
std::optional<AllanNoise> AnalyseAllanStation(const Plan& plan, const CampaignInputs& in, Observations* run) {
  auto& samples = run->allan;
  auto longest = std::max_element(samples.begin(), samples.end(), [](const auto& a, const auto& b) {
    return a.rate_deg_h.size() < b.rate_deg_h.size();
  });
  if (longest == samples.end() || longest->rate_deg_h.size() < 3) return std::nullopt;
  AllanNoise allan;
  allan.station = plan.stations[longest->station].id;
  AllanAnalysisOptions options;
  options.clip_outliers_k = in.observation_options.clip_outliers_k;
  options.threads = in.allan_threads;
  // A station's own log (the plan's data:) is named as the samples' file.
  options.source = (longest->data_path.empty() ? run->data_path : longest->data_path) + " station " + allan.station;
  options.t_offset_s = plan.stations[longest->station].settle_s;
  AllanAnalysis a = AnalyseAllan(std::move(longest->rate_deg_h), longest->tau0_s, options, longest->run_starts);
  allan.fit = std::move(a.fit);
  allan.notes = std::move(a.notes);
  allan.warnings = std::move(a.warnings);
  return allan;
}

// Notes on the data's faults, the Allan analysis' warnings, and the record
// of every change made to the data.
void AddFaultNotes(const Plan& plan, const CampaignInputs& in, CampaignFit* out) {
  std::vector<const Observations*> runs;
  for (const RunFit& r : out->runs) runs.push_back(&r.observations);
  auto& notes = out->spec.fit->notes;
  for (std::string& n : StationFaultNotes(plan, runs)) notes.push_back(std::move(n));
  if (out->allan)
    for (const std::string& w : out->allan->warnings) notes.push_back("WARNING: " + w);
  out->spec.provenance->data_edits = DataEdits(plan, in.observation_options, runs);
}

// A plan whose stations hold other temperatures than T_ref, or ramps.
bool PlanHasTemperatures(const Plan& plan) {
  for (const Station& st : plan.stations)
    if (st.temp_C != plan.T_ref_C || st.temp_ramp_C_per_min != 0.0) return true;
  return false;
}

// The covariance without the parameter `key` (its row and column).
void DropFromCovariance(const std::string& key, Spec* spec) {
  if (!spec->covariance) return;
  CovarianceSection& c = *spec->covariance;
  const auto at = std::find(c.parameters.begin(), c.parameters.end(), key);
  if (at == c.parameters.end()) return;
  const int i = static_cast<int>(at - c.parameters.begin()), n = static_cast<int>(c.parameters.size());
  std::vector<int> keep;
  for (int j = 0; j < n; ++j)
    if (j != i) keep.push_back(j);
  Eigen::MatrixXd m(n - 1, n - 1);
  for (int a = 0; a < n - 1; ++a)
    for (int b = 0; b < n - 1; ++b) m(a, b) = c.matrix(keep[a], keep[b]);
  c.matrix = m;
  c.parameters.erase(at);
}

// A plan at one temperature does not test the temperature terms: what a
// chamber's drift of a few tenths of a degree lets the fit say of them is
// no test, and the spec calls them "not tested" (no value, no bound) unless
// the data span this much.
constexpr double kTestedTemperatureSpan_C = 2.0;
void MarkTemperatureTermsNotTested(const Plan& plan, const std::vector<RunFit>& runs, Spec* spec) {
  if (PlanHasTemperatures(plan)) return;
  double lo = INFINITY, hi = -INFINITY;
  for (const RunFit& r : runs)
    for (const Bin& b : r.observations.bins) {
      lo = std::min(lo, b.temp_mean_C);
      hi = std::max(hi, b.temp_mean_C);
    }
  if (hi - lo >= kTestedTemperatureSpan_C) return;
  char note[160];
  std::snprintf(note, sizeof note, "not tested: the plan holds one temperature (the data span %.2g degC)",
                std::max(0.0, hi - lo));
  for (const char* key : {"eps_K_T1_ppm_per_C", "bias_T1_deg_h_per_C", "bias_T2_deg_h_per_C2",
                          "bias_Tdot_deg_h_per_C_min"}) {
    Estimate& e = spec->Param(key);
    if (e.fixed) continue;
    DropFromCovariance(key, spec);
    e.undetermined = true;
    e.not_significant = false;
    e.sigma.reset();
    e.upper_bound.reset();
    e.note = note;
  }
}

std::vector<std::string> DataNotes(const Plan& plan, const std::vector<RunFit>& runs) {
  std::vector<std::string> notes;
  bool measured = false, no_temperature = false;
  for (const RunFit& r : runs) {
    measured = measured || r.observations.had_table_rate;
    no_temperature = no_temperature || !r.observations.had_temperature;
  }
  if (measured)
    notes.push_back("reference rates about IRA from the data's measured table_rate_deg_s; the plan's rates only "
                    "identify the stations");
  std::string dropped;
  for (const RunFit& r : runs)
    for (size_t si = 0; si < r.observations.missing_samples.size(); ++si)
      if (r.observations.missing_samples[si] > 0)
        dropped += (dropped.empty() ? "" : ", ") + plan.stations[si].id + " (" +
                   std::to_string(r.observations.missing_samples[si]) + ")";
  if (!dropped.empty())
    notes.push_back("samples missing from the data, bridged (the bins use the samples present): " + dropped);
  if (no_temperature && PlanHasTemperatures(plan))
    notes.push_back("the data has no temp_C column: the plan's temperature setpoints (and ramps) stand in for the "
                    "measured temperature");
  return notes;
}

bool AnyTerm(const NoiseTerms& t) {
  for (double v : t.value)
    if (v > 0) return true;
  return false;
}

std::string TermSelectionNote(const FitOptions& options) {
  if (!options.select_terms) return "every term the plan determines was estimated (--all-terms)";
  return "optional terms estimated only when the data show them: backward elimination, likelihood-ratio test at "
         "1% per term, against zero (|z| >= 2.58); a term not shown is held at 0 and reported not_significant with its "
         "95% bound";
}

// The bins' own scatter sees only white noise; a misfit far beyond it means
// coloured noise correlates the bins, and the sigmas rest on the inflation.
std::string ColouredNoiseWarning(const FitResult& f) {
  char text[400];
  std::snprintf(text, sizeof text,
                "WARNING: chi2/dof %.2f of the bins weighed by their own scatter: the noise is coloured (flicker, a "
                "random walk or a Gauss-Markov term correlates the bins), so the sigmas were inflated by %.2f and "
                "may still be optimistic; give --nominal with the noise terms, or add an allan station to the plan",
                f.dof > 0 ? f.chi2 / f.dof : 0.0, f.sigma_scale);
  return text;
}


// How large the Allan station allows B or K to be: its value and sigma
// when it shows the term, else its upper bound (68% for B; 95% for K, whose
// +1/2 line a short station reaches at its last few taus only); none without
// an Allan station.
std::optional<double> AllanTermLimit(const std::optional<AllanNoise>& allan, NoiseIndex term) {
  if (!allan) return std::nullopt;
  const Estimate& e = allan->fit.terms[term];
  if (!e.undetermined) return e.value + 2.0 * e.sigma.value_or(0.0);
  if (term == kB_deg_h) return allan->fit.B_upper_bound_deg_h;
  return allan->fit.upper_bounds_k2[term];
}

// The drops of -2 log L that B and K must bring to join the noise model,
// each at the upper end of its 68% interval. B's is a balance between white
// noise (where a B at the top of its interval inflates the sigmas) and
// flicker (where leaving B out makes them too small). K, which moves the
// bias far more than B at equal likelihood, needs the 5% point of the
// chi-bar-squared of a term at its boundary (2.71): at B's 0.2 it entered
// one in six white acceptance campaigns (100 seeds), which raised their bias
// sigma to 1.47 times the white bound (bench/fit_honesty.cpp measures both).
constexpr double kFlickerMinGain = 0.2;
constexpr double kWalkMinGain = 2.71;

// The one of B and K that the residuals of a fit to these bins ask for,
// at the upper end of its 68% interval: the one that raises the likelihood
// more, never both (each explains a rise of the scatter with time; both
// would count it twice); none when neither clears its gain.
struct ResidualAsk {
  NoiseIndex term = kB_deg_h;
  double value = 0;
};
std::optional<ResidualAsk> AskOfResiduals(const std::vector<Bin>& bins, const FitResult& fit, const NoiseTerms& held,
                                          double T_ref_C, double full_scale_deg_h,
                                          const std::vector<std::string>& ids) {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  RawResidualsAndJacobian(bins, fit, T_ref_C, full_scale_deg_h, &r, &J);
  ResidualNoiseTerm B, K;
  if (!(held[kB_deg_h] > 0)) B = CorrelatedTermOfResiduals(bins, held, kB_deg_h, J, r, ids);
  if (!(held[kK_deg_h_rt_h] > 0)) K = CorrelatedTermOfResiduals(bins, held, kK_deg_h_rt_h, J, r, ids);
  const bool walk = K.gain > B.gain && K.gain >= kWalkMinGain;
  if (!walk && B.gain < kFlickerMinGain) return std::nullopt;
  const double v = walk ? K.upper : B.upper;
  if (!(v > 0)) return std::nullopt;
  return ResidualAsk{walk ? kK_deg_h_rt_h : kB_deg_h, v};
}

// Whether the residuals' ask rests on one station: it lies beyond the
// others' noise (fit_checks.h, kFaultSigmas), and the fit without it asks
// for less than a third of the term (noise spreads over the stations; a
// fault at a station that either of a pair, or the model's free terms, can
// follow leaves chi2 above a coloured noise's, and is found by this, the
// standard's test: no noise term grows to hide a misfit at some stations).
// Fills `without` with what that fit asks for.
bool AskRestsOnOneStation(const Plan& plan, const RunFit& run, const StationInfluence& worst, const NoiseTerms& held,
                          const ResidualAsk& ask, double full_scale_deg_h, const FitOptions& options,
                          double* without) {
  if (worst.allan || !BeyondTheOthersNoise(run.fit, worst)) return false;
  const std::vector<Bin> kept = BinsWithoutStation(run.observations.bins, plan.FindStation(worst.id));
  const FitResult fit = FitBins(plan, kept, nullptr, plan.T_ref_C, full_scale_deg_h, options);
  if (!fit.converged) return false;
  const std::optional<ResidualAsk> rest =
      AskOfResiduals(kept, fit, held, plan.T_ref_C, full_scale_deg_h, plan.StationIds());
  *without = rest && rest->term == ask.term ? rest->value : 0.0;
  return ask.value > kFlickerContradiction * *without;
}

std::string FaultNotNoiseWarning(const std::string& station, const FitResult& fit,
                                 const std::vector<StationInfluence>& influences) {
  return "WARNING: the misfit sits at station " + station + " (" + WorstStationsText(fit, influences) +
         "): a fault there, not noise; no flicker is fitted to hide it";
}

// A held value the data contradict by more than this many of the
// estimate's sigmas (inflated by chi2 when the noise model misses).
constexpr double kContradictedSigmas = 5.0;

// The fit with a held term freed, its sigmas as the campaign's would be:
// without a nominal, with the B or K its own residuals ask for (the white
// sigmas of the bins alone put a held bias 5 sigma out that the noise puts
// at 2).
FitResult FreedFit(const Plan& plan, const CampaignInputs& in, const std::vector<Bin>& bins, double full_scale_deg_h,
                   FitOptions freed) {
  FitResult f = FitBins(plan, bins, in.nominal, plan.T_ref_C, full_scale_deg_h, freed);
  if (in.nominal || !f.converged) return f;
  std::optional<NoiseTerms> held = HeldForResidualSearch(bins, plan.sample_rate_hz, freed.noise_model);
  if (!held) return f;
  const std::optional<ResidualAsk> ask =
      AskOfResiduals(bins, f, *held, plan.T_ref_C, full_scale_deg_h, plan.StationIds());
  if (!ask) return f;
  (*held)[ask->term] = ask->value;
  freed.noise_model = *held;
  FitResult coloured = FitBins(plan, bins, in.nominal, plan.T_ref_C, full_scale_deg_h, freed);
  return coloured.converged ? coloured : f;
}

// Each term the user holds (--fix) that the plan determines, estimated
// from the first run instead: a warning when the data contradict the held
// value, which then sits in every residual (a --fix x.bias_deg_h=5000 the
// data put at 3: a random walk of 2e4 deg/h/sqrt(h) grew to carry it,
// eps_K's sigma 20 times its own). True when one does: no noise term is
// then fitted to the residuals to hide it.
bool WarnHeldTermsTheDataContradict(const Plan& plan, const CampaignInputs& in, const CampaignFit& fitted,
                                    double full_scale_deg_h, const FitOptions& options,
                                    std::vector<std::string>* notes) {
  const RunFit& run = fitted.runs.front();
  bool contradicted = false;
  for (int k = 0; k < kNumParams; ++k) {
    if (options.terms[k].mode != TermMode::kFixed) continue;
    FitOptions freed = options;
    freed.terms[k].mode = TermMode::kFree;
    const FitResult f = FreedFit(plan, in, run.observations.bins, full_scale_deg_h, freed);
    if (!f.converged || !f.id.is_determined[k] || !f.sigma[k] || !(*f.sigma[k] > 0)) continue;
    const double held = FileValue(run.fit.blocks, k), estimated = FileValue(f.blocks, k);
    const double z = (held - estimated) / *f.sigma[k];
    if (!(std::abs(z) > kContradictedSigmas)) continue;
    contradicted = true;
    const std::string key = ParamKeys{plan.triad_axis}.KeyOf(k);
    char sigmas[32];
    std::snprintf(sigmas, sizeof sigmas, "%.3g", std::abs(z));
    notes->push_back("WARNING: the data contradict the held " + key + " = " + MessageNumber(held) + " " +
                     kParams[k].unit + ": estimated, it is " + MessageNumber(estimated) + " +/- " +
                     MessageNumber(*f.sigma[k]) + " " + kParams[k].unit + " (the held value " + sigmas +
                     " sigma from it); its misfit is in every residual and no flicker is fitted to hide it; hold "
                     "the value the gyro has, or let the fit estimate it");
  }
  return contradicted;
}

// The station a fault rests on, as a warning names it: "A", or "A or B"
// when the fit without B fits about as well (a pair measuring the same
// input that disagree, the data unable to say which is off).
std::string FaultStationText(const std::vector<StationInfluence>& influences) {
  const StationInfluence& a = influences.front();
  if (influences.size() > 1 && !influences[1].allan && influences[1].chi2_without <= 2 * a.chi2_without)
    return a.id + " or " + influences[1].id + " (either alone leaves the others fitting)";
  return a.id;
}

std::string AskText(const char* name, double value, const char* unit) {
  return std::string(name) + " = " + MessageNumber(value) + unit;
}

// Why the residuals' ask is a misfit, not noise, as the warning that says
// so; "" when it is noise. In order: it rests on one station; a term so
// large would show inside every bin, and their own scatter contradicts it;
// the Allan station, which measures the terms directly, contradicts it (by
// three times what each allows).
std::string AskContradiction(const Plan& plan, const CampaignFit& fitted, const std::vector<StationInfluence>& worst,
                             const NoiseTerms& held, const ResidualAsk& ask, double full_scale_deg_h,
                             const FitOptions& options) {
  const RunFit& run = fitted.runs.front();
  const char* name = ask.term == kB_deg_h ? "flicker B" : "a rate random walk K";
  const char* unit = ask.term == kB_deg_h ? " deg/h" : " deg/h/sqrt(h)";
  double without = 0;
  if (!worst.empty() && AskRestsOnOneStation(plan, run, worst.front(), held, ask, full_scale_deg_h, options, &without))
    return FaultNotNoiseWarning(FaultStationText(worst), run.fit, worst) + " (the residuals ask for " +
           AskText(name, ask.value, unit) + ", without that station for " + MessageNumber(without) + unit + ")";
  const std::string asked = "WARNING: the bins' residuals ask for " + AskText(name, ask.value, unit) + ", beyond the ";
  const std::string drive = "; the residuals that drive it: " + WorstStationsText(run.fit, worst);
  // A +/-300 deg/s pair 0.3% off at one of a triad's mounts asked for
  // B = 1070 deg/h of a MEMS gyro whose bins allow 170.
  const std::optional<double> in_bins = TermTheBinsScatterAllows(run.observations.bins, plan.sample_rate_hz, ask.term);
  if (in_bins && ask.value > kFlickerContradiction * *in_bins)
    return asked + MessageNumber(*in_bins) + unit + " that the bins' own scatter allows (such noise would show "
           "inside every bin): a misfit, not noise; not used" + drive;
  const std::optional<double> limit = AllanTermLimit(fitted.allan, ask.term);
  if (limit && ask.value > kFlickerContradiction * *limit)
    return asked + MessageNumber(*limit) + unit + " that station " + fitted.allan->station + " allows: not used" +
           drive;
  return "";
}

// Without a nominal: when the noise model has no flicker or no random walk,
// what the first run's residuals show of them (noise_likelihood.h) joins
// it, with N from the Allan station or else the bins' own scatter, held to
// what the Allan station allows. Not when the misfit sits at a few
// stations or the ask is contradicted (AskContradiction): a warning then
// names the stations, and *misfit_named is set. True when it changed the
// model, which the runs are then fitted with again.
bool AddCampaignFlicker(const Plan& plan, const CampaignFit& fitted, double full_scale_deg_h, FitOptions* options,
                        std::vector<std::string>* notes, bool* misfit_named) {
  const RunFit& run = fitted.runs.front();
  const int n = static_cast<int>(run.observations.bins.size());
  if (n <= static_cast<int>(run.fit.id.determined.size()) + 2) return false;
  const std::optional<NoiseTerms> held =
      HeldForResidualSearch(run.observations.bins, plan.sample_rate_hz, options->noise_model);
  if (!held) return false;
  NoiseTerms terms = *held;
  const std::vector<StationInfluence> influences = StationInfluences(
      plan, run.observations.bins, run.fit, nullptr, full_scale_deg_h, *options);
  const std::string local = StationCarryingTheMisfit(run.fit, influences);
  std::string refused = local.empty() ? "" : FaultNotNoiseWarning(local, run.fit, influences);
  const std::optional<ResidualAsk> ask =
      refused.empty()
          ? AskOfResiduals(run.observations.bins, run.fit, terms, plan.T_ref_C, full_scale_deg_h, plan.StationIds())
          : std::nullopt;
  if (ask) refused = AskContradiction(plan, fitted, influences, terms, *ask, full_scale_deg_h, *options);
  if (!refused.empty()) {
    notes->push_back(refused);
    *misfit_named = true;
    return false;
  }
  if (!ask) return false;
  const NoiseIndex term = ask->term;
  const std::optional<double> limit = AllanTermLimit(fitted.allan, term);
  const bool capped = limit && ask->value > *limit;
  const double v = capped ? *limit : ask->value;
  terms[term] = v;
  char text[240];
  std::snprintf(text, sizeof text,
                "; %s = %.3g%s from the bins' residuals (restricted likelihood, upper end of its 68%% interval%s)",
                term == kK_deg_h_rt_h ? "K" : "B", v, term == kB_deg_h ? " deg/h" : " deg/h/sqrt(h)",
                capped ? ", held to what the Allan station allows" : "");
  options->noise_model_source = (options->noise_model ? options->noise_model_source
                                                       : "N from the scatter inside the bins (median)") + text;
  options->noise_model = terms;
  return true;
}

// The sign check of every run (fit_checks.h): throws when the data fit far
// better with the rotation sense reversed; a note when the plan cannot tell.
void CheckRunsRateSign(const Plan& plan, const CampaignInputs& in, double full_scale_deg_h, const FitOptions& options,
                       CampaignFit* out, std::vector<std::string>* notes) {
  std::string note;
  for (const RunFit& r : out->runs)
    note = CheckRateSign(plan, r.observations.bins, r.fit, in.nominal, full_scale_deg_h, options,
                         r.observations.data_path);
  if (!note.empty()) notes->push_back(note);
}

// A gyro whose output is one value over the whole log (every bin the same
// mean, no scatter): dead, or its column filled with one value. Refused by
// name: it read "no scatter to estimate its noise from", and with a nominal
// an infinite scale factor error in the spec.
void CheckOutputVaries(const Plan& plan, const std::vector<Bin>& bins, const std::string& data_path) {
  for (const Bin& b : bins)
    if (b.sample_var_deg_h2 > 0 || b.mean_output_deg_h != bins.front().mean_output_deg_h) return;
  if (bins.empty()) return;
  throw Error(data_path, 0,
              GyroOf(plan) + "the output is " + MessageNumber(bins.front().mean_output_deg_h) +
                  " deg/h in every sample of every station: a dead gyro, or its column filled with one value; "
                  "nothing to calibrate; nothing written");
}

// The fit of one run's bins: its lag's with a chamber's log.
void FitRun(const Plan& plan, const CampaignInputs& in, double full_scale_deg_s, const FitOptions& options,
            RunFit* run_fit) {
  RunFit& run = *run_fit;
  if (plan.temperature_source == TemperatureSource::kChamber) {
    LagFit lagged = FitThermalLag(plan, run.chamber_bins, in.nominal, plan.T_ref_C,
                                  units::DegSToDegH(full_scale_deg_s), options);
    run.fit = std::move(lagged.fit);
    if (run.fit.converged) run.observations.bins = std::move(lagged.bins);
  } else {
    run.fit = FitBins(plan, run.observations.bins, in.nominal, plan.T_ref_C, units::DegSToDegH(full_scale_deg_s),
                      options);
  }
}

// Fits every run's bins; false (with the failing run named) when one does
// not converge. A refusal of the data that names no file (a dead gyro's
// constant output) is given the run's log, and a triad's gyro.
bool FitRuns(const Plan& plan, const CampaignInputs& in, double full_scale_deg_s, const FitOptions& options,
             CampaignFit* out) {
  for (RunFit& run : out->runs) {
    try {
      FitRun(plan, in, full_scale_deg_s, options, &run);
    } catch (const Error& e) {
      if (!e.file().empty()) throw;
      const std::string who = e.problem().rfind("gyro ", 0) == 0 ? "" : GyroOf(plan);
      throw Error(run.observations.data_path, 0, who + e.problem());
    }
    if (!run.fit.converged) {
      out->failed_data_path = run.observations.data_path;
      out->solver_report = run.fit.solver_report;
      // A spike of 1e10 deg/h failed the solver with "singular", naming
      // nothing: the faults found in the data go with the failure.
      for (std::string n : StationFaultNotes(plan, {&run.observations})) {
        if (n.rfind(kWarningPrefix, 0) == 0) n = n.substr(std::string(kWarningPrefix).size());
        out->solver_report += "; the data hold a fault that may be why: " + n;
      }
      return false;
    }
  }
  return true;
}

// A log whose temp_C the plan calls the sensor's but whose misfit a lag
// explains (thermal_lag_fit.h): refused, naming the mistake and the key, or
// with --accept-misfit a warning.
void CheckThermalLag(const Plan& plan, const CampaignInputs& in, double full_scale_deg_h, const FitOptions& options,
                     const CampaignFit& out, std::vector<std::string>* notes) {
  for (const RunFit& r : out.runs) {
    const LagDiagnosis d =
        DiagnoseThermalLag(plan, r.observations.bins, r.fit, in.nominal, plan.T_ref_C, full_scale_deg_h, options);
    if (!d.fired) continue;
    if (!in.accept_misfit) throw Error(r.observations.data_path, 0, d.message + "; nothing written");
    notes->push_back(kWarningPrefix + d.message + " (written with --accept-misfit)");
  }
}

// Why the lag measured from the columns is undetermined, and its bounds in
// *e (the runs' largest, held at no lag) when every run gives one: the
// columns the same readings in a run, the chamber not moving enough, or the
// lag not shown against none (sensor_lag.h).
std::string UndeterminedColumnsNote(const std::vector<RunFit>& runs, Estimate* e) {
  bool same = false, bounded = true;
  std::array<double, 2> bound = {0, 0};
  for (const RunFit& r : runs) {
    const ThermalLagEstimate& l = *r.fit.thermal_lag;
    same = same || l.same_readings;
    if (l.sigma_s) {  // shown in this run, not in another: its value bounds it
      bound[0] = std::max(bound[0], l.value_s + *l.sigma_s);
      bound[1] = std::max(bound[1], l.value_s + 2 * *l.sigma_s);
    } else if (l.upper_bound_s) {
      bound[0] = std::max(bound[0], (*l.upper_bound_s)[0]);
      bound[1] = std::max(bound[1], (*l.upper_bound_s)[1]);
    } else {
      bounded = false;
    }
  }
  e->value = 0.0;
  if (same)
    return "the data do not determine the gyro's lag behind the chamber (temp_chamber_C and temp_C are the same "
           "readings: one thermometer logged in both?)";
  if (!bounded)
    return "the data do not determine the gyro's lag behind the chamber (temp_chamber_C does not move enough)";
  e->upper_bound = bound[0];
  e->upper_bound_k2 = bound[1];
  return "the data do not determine the gyro's lag behind the chamber (it does not show against none, the optional "
         "terms' 1% test): upper_bound at k = 1, upper_bound_k2 at k = 2 (95%)";
}

// The thermal lag of a chamber's log in the spec: the runs' mean and its
// sigma as CombineRuns takes them, and its covariance with the parameters.
void PutThermalLag(const std::vector<RunFit>& runs, Spec* spec) {
  const auto& first = runs.front().fit.thermal_lag;
  if (!first) return;
  Estimate e;
  const double n = static_cast<double>(runs.size());
  double sum = 0, sum2 = 0, var_sum = 0;
  bool undetermined = false;
  for (const RunFit& r : runs) {
    const ThermalLagEstimate& l = *r.fit.thermal_lag;
    sum += l.value_s;
    sum2 += l.value_s * l.value_s;
    undetermined = undetermined || !l.sigma_s;
    var_sum += l.sigma_s ? *l.sigma_s * *l.sigma_s : 0.0;
  }
  e.value = sum / n;
  if (undetermined) {
    e.undetermined = true;
    e.note = first->from_columns ? UndeterminedColumnsNote(runs, &e)
                                 : "the data do not determine the gyro's lag behind the chamber (chi2 does not curve "
                                   "along it)";
    spec->thermal_lag = e;
    return;
  }
  const double scatter = runs.size() > 1 ? std::sqrt(std::max(0.0, (sum2 - n * e.value * e.value) / (n - 1)) / n) : 0;
  e.sigma = std::max(scatter, std::sqrt(var_sum) / n);
  spec->thermal_lag = e;
  if (!spec->covariance) return;
  CovarianceSection& c = *spec->covariance;
  const int m = static_cast<int>(c.parameters.size());
  Eigen::VectorXd cross = Eigen::VectorXd::Zero(m);
  for (const RunFit& r : runs) {
    const ThermalLagEstimate& l = *r.fit.thermal_lag;
    for (int a = 0; a < static_cast<int>(r.fit.id.determined.size()); ++a) {
      const auto at = std::find(c.parameters.begin(), c.parameters.end(), kParams[r.fit.id.determined[a]].key);
      if (at != c.parameters.end()) cross(at - c.parameters.begin()) += l.covariance_with_params(a) / (n * n);
    }
  }
  Eigen::MatrixXd grown = Eigen::MatrixXd::Zero(m + 1, m + 1);
  grown.topLeftCorner(m, m) = c.matrix;
  grown.block(0, m, m, 1) = cross;
  grown.block(m, 0, 1, m) = cross.transpose();
  grown(m, m) = *e.sigma * *e.sigma;
  c.matrix = grown;
  c.parameters.push_back(kThermalLag.key);
}

// The lag between the gyro's sensor (temp_C) and the chamber's
// temp_chamber_C, measured in each run that logs both (sensor_lag.h):
// refused, naming the header's line, when the chamber's column lags the
// sensor's (a negative lag, or the columns swapped). Every run or none.
std::vector<SensorLag> MeasureSensorLags(const std::vector<Observations>& runs) {
  std::vector<SensorLag> lags;
  for (const Observations& obs : runs) {
    if (obs.had_chamber_temperature != runs.front().had_chamber_temperature)
      throw Error(obs.data_path, static_cast<int>(obs.header_line),
                  std::string(obs.had_chamber_temperature ? "has" : "lacks") + " a temp_chamber_C column, and " +
                      runs.front().data_path + (obs.had_chamber_temperature ? " lacks" : " has") +
                      " one: the runs of one fit measure the thermal lag in every run or in none");
    if (!obs.had_chamber_temperature) continue;
    lags.push_back(MeasureSensorLag(obs.bins));
    if (lags.back().chamber_lags_sensor)
      throw Error(obs.data_path, static_cast<int>(obs.header_line),
                  ChamberLagsSensorMessage(lags.back()) + "; nothing written");
  }
  return lags;
}

// The measured lags as the runs' lag estimates (no covariance with the
// parameters: the temperatures' noise is not the gyro's), and their notes.
void PutSensorLags(const std::vector<SensorLag>& lags, std::vector<RunFit>* runs, std::vector<std::string>* notes) {
  for (size_t i = 0; i < lags.size(); ++i) {
    const LagFitOfColumns& f = lags[i].forward;
    ThermalLagEstimate e;
    e.value_s = f.shown ? f.lag_s : 0.0;
    if (f.shown) e.sigma_s = f.sigma_s;
    if (f.bounded()) e.upper_bound_s = {f.upper_bound_s, f.upper_bound_k2_s};
    e.from_columns = true;
    e.same_readings = f.same_readings;
    e.covariance_with_params = Eigen::VectorXd::Zero(static_cast<int>((*runs)[i].fit.id.determined.size()));
    (*runs)[i].fit.thermal_lag = e;
    const std::string note = SensorLagNote(lags[i]);
    notes->push_back(runs->size() > 1 ? note + " (" + (*runs)[i].observations.data_path + ")" : note);
  }
}

// The options every run is fitted with again when one run keeps an
// optional term another dropped (the term then estimated in all);
// *refit says whether any was.
FitOptions SharedTerms(const FitOptions& options, const std::vector<RunFit>& runs, bool* refit) {
  FitOptions shared = options;
  for (int k = kNumCoreParams; k < kNumParams; ++k) {
    bool kept = false, dropped = false;
    for (const RunFit& r : runs) {
      kept = kept || (r.fit.tests[k].tested && !r.fit.tests[k].dropped);
      dropped = dropped || r.fit.tests[k].dropped;
    }
    if (kept && dropped) {
      shared.terms[k].mode = TermMode::kFree;
      *refit = true;
    }
  }
  return shared;
}

// An implausible spec that one station's fault explains is refused naming
// the station (fit_checks.h), before the refusal that suspects a unit slip.
void RefuseStationBehindImplausibleSpec(const CampaignInputs& in, const Spec& spec, double full_scale_deg_h,
                                        const FitOptions& options, const std::vector<RunFit>& runs) {
  const Plan& plan = *in.plan;
  const std::optional<int> k = ImplausibleSpecParameter(spec, plan.grade);
  if (!k) return;
  for (const RunFit& r : runs) {
    const std::string text =
        StationBehindImplausibleFit(plan, r.observations.bins, *k, in.nominal, full_scale_deg_h, options);
    if (!text.empty()) throw Error(r.observations.data_path, 0, GyroOf(plan) + text + "; nothing written");
  }
}

// The fitted spec of the converged runs: refused when implausible; the
// temperature terms a one-temperature plan did not test; the test
// conditions; the equipment's share of every sigma (from the first run's
// bins); and every note: the data's, its faults, the checks', chi2's.
void MakeSpec(const CampaignInputs& in, double full_scale_deg_s, const FitOptions& options, const FitOptions& shared,
              std::vector<std::string> check_notes, bool misfit_named, CampaignFit* out) {
  const Plan& plan = *in.plan;
  const double full_scale_deg_h = units::DegSToDegH(full_scale_deg_s);
  out->spec = MakeFittedSpec(plan, in.nominal, out->runs, out->estimate, full_scale_deg_s, in.provenance, in.options,
                             out->allan ? &*out->allan : nullptr);
  PutThermalLag(out->runs, &out->spec);
  RefuseStationBehindImplausibleSpec(in, out->spec, full_scale_deg_h, shared, out->runs);
  RefuseImplausibleSpec(out->spec, plan.grade, out->runs.front().observations.data_path, "", plan.triad_axis);
  MarkTemperatureTermsNotTested(plan, out->runs, &out->spec);
  RecordTestConditions(plan, &out->spec);
  const RunFit& first = out->runs.front();
  std::vector<BudgetTerm> budget =
      EquipmentBudget(plan, first.observations.bins, first.fit, in.nominal, full_scale_deg_h, shared);
  const std::vector<BudgetTerm> held =
      HeldTermsBudget(plan, first.observations.bins, first.fit, in.nominal, full_scale_deg_h, shared);
  budget.insert(budget.end(), held.begin(), held.end());
  ApplyBudget(budget, &out->spec);
  out->spec.fit->notes = DataNotes(plan, out->runs);
  if (!held.empty()) out->spec.fit->notes.push_back(HeldTermsNote(held, first.fit));
  out->spec.fit->term_selection = TermSelectionNote(options);
  AddFaultNotes(plan, in, out);
  for (const RunFit& r : out->runs) {
    const std::string chi2 =
        Chi2Note(r.fit, StationInfluences(plan, r.observations.bins, r.fit, in.nominal, full_scale_deg_h, shared));
    if (!chi2.empty())
      check_notes.push_back(out->runs.size() > 1 ? chi2 + " (" + r.observations.data_path + ")" : chi2);
  }
  auto& notes = out->spec.fit->notes;
  notes.insert(notes.end(), check_notes.begin(), check_notes.end());
  RecordThermalHysteresis(out->runs, &out->spec);
  // Not when a misfit was named: the noise is not what the chi2 says then.
  if (!in.nominal && !options.noise_model && first.fit.sigma_scale > 1 && !misfit_named)
    notes.push_back(ColouredNoiseWarning(first.fit));
}

}  // namespace

CampaignFit FitCampaign(const CampaignInputs& in, std::vector<Observations> observations) {
  if (observations.empty()) throw Error("no runs of the plan given: a fit needs at least one data file");
  std::string why;  // before the runs: a refusal while fitting them names their log
  if (!in.options.IsValid(&why)) throw Error(why);
  const Plan& plan = *in.plan;
  const double full_scale_deg_s = FullScaleFor_deg_s(plan, in.nominal);
  CampaignFit out;
  const std::vector<SensorLag> sensor_lags = MeasureSensorLags(observations);
  for (Observations& obs : observations) {
    CheckOutputVaries(plan, obs.bins, obs.data_path);
    CheckOutputScale(plan, obs.bins, obs.data_path);
    RunFit run;
    if (plan.temperature_source == TemperatureSource::kChamber) run.chamber_bins = obs.bins;
    run.observations = std::move(obs);
    out.runs.push_back(std::move(run));
  }
  // Without a nominal, the Allan analysis of the plan's allan station is the
  // noise model (coloured noise correlates the bins; their own scatter only
  // sees white noise).
  ReportProgress("fit", 0.0);
  out.allan = AnalyseAllanStation(plan, in, &out.runs.front().observations);
  ReportProgress("fit", 0.2);
  FitOptions options = in.options;
  if (!in.nominal && out.allan && !options.noise_model && AnyTerm(DetectedTerms(out.allan->fit))) {
    options.noise_model = DetectedTerms(out.allan->fit);
    options.noise_model_source = "the noise terms of the Allan analysis of station " + out.allan->station;
  }
  if (!FitRuns(plan, in, full_scale_deg_s, options, &out)) return out;
  ReportProgress("fit", 0.5);
  std::vector<std::string> check_notes;
  CheckRunsRateSign(plan, in, units::DegSToDegH(full_scale_deg_s), options, &out, &check_notes);
  // Before any flicker joins the noise model: flicker fitted to the
  // residuals would take a lag's misfit for noise.
  CheckThermalLag(plan, in, units::DegSToDegH(full_scale_deg_s), options, out, &check_notes);
  bool misfit_named =
      WarnHeldTermsTheDataContradict(plan, in, out, units::DegSToDegH(full_scale_deg_s), options, &check_notes);
  if (!in.nominal && !misfit_named &&
      AddCampaignFlicker(plan, out, units::DegSToDegH(full_scale_deg_s), &options, &check_notes, &misfit_named) &&
      !FitRuns(plan, in, full_scale_deg_s, options, &out))
    return out;
  // The runs share one model: a term any run shows is estimated in all.
  bool refit = false;
  const FitOptions shared = SharedTerms(options, out.runs, &refit);
  if (refit && !FitRuns(plan, in, full_scale_deg_s, shared, &out)) return out;
  ReportProgress("fit", 0.9);
  out.converged = true;
  PutSensorLags(sensor_lags, &out.runs, &check_notes);
  out.estimate = CombineRuns(out.runs);
  MakeSpec(in, full_scale_deg_s, options, shared, std::move(check_notes), misfit_named, &out);
  ReportProgress("fit", 1.0);
  return out;
}

}  // namespace gyrocal
