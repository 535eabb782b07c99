#include "estimators/allan_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/error.h"
#include "calib/params.h"
#include "calib/progress_hook.h"
#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/simulate.h"
#include "calib/spec.h"

namespace gyrocal {

namespace {

// --taus all stops where the passes would cost more than this many terms in
// all (about two seconds here), but not before m = 100.
constexpr double kAllTausBudget = 2e10;

// Outliers: counted and warned of, with the first ones' times; clipped at
// K when asked (in x, which is then writable).
void ScanAndClip(const double* x, double* writable, size_t n, double tau0_s, const AllanAnalysisOptions& o,
                 AllanAnalysis* out) {
  const double k = o.clip_outliers_k.value_or(kOutlierWarnSigmas);
  out->outliers = o.clip_outliers_k ? ScanOutliers(writable, n, k, true, 5, o.threads)
                                    : ScanOutliers(x, n, k, 5, o.threads);
  const OutlierScan& scan = out->outliers;
  if (scan.count == 0) return;
  std::string when;
  for (int64_t i : scan.first)
    when += (when.empty() ? "" : ", ") + MessageNumber(o.t_offset_s + static_cast<double>(i) * tau0_s);
  out->warnings.push_back(
      o.source + ": " + std::to_string(scan.count) + " samples lie beyond " + MessageNumber(k) +
      " robust sigmas (MAD about the local line, " + MessageNumber(scan.robust_sigma) + " " + o.unit +
      "), the first at t = " + when + (o.t_offset_s > 0 ? " s from the station's start" : " s from the series' start") +
      (o.clip_outliers_k ? ": clipped" : "; --clip-outliers K clips them at K robust sigmas"));
  if (o.clip_outliers_k)
    out->notes.push_back(std::to_string(scan.clipped) + " outlier samples clipped at " + MessageNumber(k) +
                         " robust sigmas");
  else
    out->notes.push_back(std::to_string(scan.count) + " outlier samples beyond " + MessageNumber(k) +
                         " robust sigmas, not clipped: the terms rest on them");
}

// A model that misses the data is never silent: the taus it misses (beyond
// chance at the curve's 0.1% level, CheckNoiseModel) are named, and its sigmas
// are inflated by sqrt(chi2/dof) when that exceeds 1.
void JudgeModel(const AllanAnalysisOptions& o, AllanAnalysis* out) {
  const NoiseModelCheck& check = out->check;
  if (check.missed == 0) return;
  out->sigma_inflation = std::max(1.0, std::sqrt(check.chi2_per_dof.value_or(1.0)));
  for (Estimate& e : out->fit.terms)
    if (e.sigma) *e.sigma *= out->sigma_inflation;
  char text[160];
  std::snprintf(text, sizeof text, "%d of %zu taus: ", check.missed, check.taus.size());
  out->warnings.push_back(o.source + ": the noise model misses the data beyond chance (0.1% over the curve) at " + text +
                          check.MissedText() + "; sigmas inflated by " + MessageNumber(out->sigma_inflation) +
                          " (sqrt(chi2/dof))");
  out->notes.push_back("the model misses the data at " + std::to_string(check.missed) + " of " +
                       std::to_string(check.taus.size()) + " taus (" + check.MissedText() + "); sigmas inflated by " +
                       MessageNumber(out->sigma_inflation));
}

// The deviation of the rate x[0..n) by its phase about its mean, written
// to phase[0..n] (which may be x); the scan's block sums give the mean and
// where the phase's second thread starts.
std::vector<AdevPoint> Deviation(const double* x, double* phase, size_t n, double tau0_s, const OutlierScan& scan,
                                 const std::vector<int64_t>& ms, const AllanAnalysisOptions& o) {
  const size_t blocks_before = scan.block_sums.size() / 2;
  double sum_before = 0;
  for (size_t b = 0; b < blocks_before; ++b) sum_before += scan.block_sums[b];
  RateToPhaseAboutMean(x, n, tau0_s, scan.sum / static_cast<double>(n), phase, blocks_before * kOutlierBlockSamples,
                       sum_before);
  const std::vector<AdevPoint> adev = AllanDeviation(SeriesView(phase, n + 1), tau0_s, ms, o.threads);
  if (adev.empty()) throw Error(o.source, 0, "no Allan deviation could be computed");
  bool all_zero = true;
  for (const auto& p : adev) all_zero = all_zero && p.adev == 0;
  if (all_zero) throw Error(o.source, 0, "the rate is constant: its Allan deviation is zero at every tau");
  return adev;
}

// A series with a NaN or an infinity (from memory: a file's reader refuses
// them first) has no deviation: the first such sample is named.
[[noreturn]] void RefuseNonFinite(int64_t i, double tau0_s, const AllanAnalysisOptions& o) {
  throw Error(o.source, 0,
              "sample " + std::to_string(i) + " (t = " + MessageNumber(o.t_offset_s + static_cast<double>(i) * tau0_s) +
                  " s) is not a finite number (NaN or infinity): the rate must be finite (cut the series there, "
                  "or fill the gap, before the analysis)");
}

// The longest contiguous run of a series cut by gaps, moved to its front.
size_t KeepLongestRun(Samples* rate, const std::vector<int64_t>& run_starts, double tau0_s, AllanAnalysis* out) {
  if (run_starts.empty()) return rate->size();
  std::vector<int64_t> edges = {0};
  edges.insert(edges.end(), run_starts.begin(), run_starts.end());
  edges.push_back(static_cast<int64_t>(rate->size()));
  size_t best = 0;
  for (size_t r = 1; r + 1 < edges.size(); ++r)
    if (edges[r + 1] - edges[r] > edges[best + 1] - edges[best]) best = r;
  const int64_t begin = edges[best], end = edges[best + 1];
  std::copy(rate->begin() + begin, rate->begin() + end, rate->begin());
  out->notes.push_back("the series is cut by " + std::to_string(run_starts.size()) +
                       " gap(s): its longest contiguous run analysed, " + MessageNumber((end - begin) * tau0_s) +
                       " s of " + MessageNumber(static_cast<double>(rate->size()) * tau0_s) + " s, from sample " +
                       std::to_string(begin));
  return static_cast<size_t>(end - begin);
}

}  // namespace

bool AllanAnalysisOptions::IsValid(std::string* why) const {
  if (clip_outliers_k && !(*clip_outliers_k > 0)) {
    *why = "--clip-outliers: K must be positive";
    return false;
  }
  if (fit.tau_min_s && !(*fit.tau_min_s > 0)) {
    *why = "--tau-min: must be positive (s)";
    return false;
  }
  if (spacing == TauSpacing::kList && tau_list_s.empty()) {
    *why = "--taus: no taus given";
    return false;
  }
  const NumberRange& taus_s = InputRange("tau_s");
  for (const double t : tau_list_s)
    if (!(t > 0) || !InRange(t, taus_s)) {
      *why = "--taus: " + MessageNumber(t) + " is not a positive number of seconds in " + RangeText(taus_s);
      return false;
    }
  // A thread each: a billion would exhaust the machine before the first tau.
  if (threads < 1 || threads > kMaxAllanThreads) {
    *why = "--threads: " + std::to_string(threads) + " is not a number of threads (1 to " +
           std::to_string(kMaxAllanThreads) + ")";
    return false;
  }
  return true;
}

std::string AllanAnalysis::SourceText(const std::string& source) const {
  std::string joined;
  for (const std::string& n : notes) joined += (joined.empty() ? "" : "; ") + n;
  return joined.empty() ? source : source + " (" + joined + ")";
}

Spec NoiseSpec(const AllanAnalysis& analysis, const std::optional<Spec>& existing, const std::string& source) {
  Spec spec;
  if (existing) {
    spec = *existing;
  } else {
    for (int k = 0; k < kFirstGParam; ++k) spec.parameters[k].undetermined = true;  // g-terms: not in the model
  }
  ApplyNoiseFit(analysis.fit, analysis.SourceText(source), &spec);
  return spec;
}

std::vector<int64_t> ChooseAveragingFactors(const AllanAnalysisOptions& o, int64_t n, double tau0_s,
                                            std::vector<std::string>* warnings) {
  std::vector<double> taus = o.tau_list_s;
  std::sort(taus.begin(), taus.end());  // the table, the fit and the plot go by tau
  bool capped = false;
  const int64_t max_all = std::max<int64_t>(100, static_cast<int64_t>(kAllTausBudget / static_cast<double>(n)));
  std::vector<int64_t> ms = AveragingFactors(o.spacing, n, tau0_s, taus, max_all, &capped);
  // A listed tau below the sample interval would be taken as tau0 itself
  // (a row the user did not ask for, twice where two such taus were given).
  if (o.spacing == TauSpacing::kList)
    for (double t : taus)
      if (t < tau0_s * (1 - 1e-9))
        throw Error("--taus: " + MessageNumber(t) + " s is shorter than the data's sample interval (tau0 = " +
                    MessageNumber(tau0_s) + " s)");
  for (size_t i = 0; i < ms.size(); ++i)
    if (o.spacing == TauSpacing::kList && ms[i] > (n - 1) / 2)
      throw Error("--taus: " + MessageNumber(taus[i]) + " s is longer than half the run (" +
                  MessageNumber(static_cast<double>(n) * tau0_s / 2) + " s)");
  if (capped)
    warnings->push_back("--taus all on " + std::to_string(n) + " samples: stopping at m = " + std::to_string(max_all) +
                        " (tau = " + MessageNumber(static_cast<double>(max_all) * tau0_s) +
                        " s); use octave or a list for longer taus");
  return ms;
}

namespace {

// The analysis of the rate x[0..n), its phase written to phase[0..n]: x
// itself (then clipped in place when asked), or a buffer of its own (x
// only read; no clip).
AllanAnalysis Analyse(const double* x, double* phase, size_t n, double tau0_s, const AllanAnalysisOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  AllanAnalysis out;
  out.tau0_s = tau0_s;
  out.samples = static_cast<int64_t>(n);
  if (n < 3) throw Error(o.source, 0, "too few samples for an Allan deviation (" + std::to_string(n) + ")");
  if (!(tau0_s > 0) || !InRange(tau0_s, InputRange("tau_s")))
    throw Error(o.source, 0, "the sample interval " + MessageNumber(tau0_s) + " s is outside " +
                                 RangeText(InputRange("tau_s")) + ": the deviations would not be numbers");
  ScanAndClip(x, x == phase ? phase : nullptr, n, tau0_s, o, &out);
  if (out.outliers.first_non_finite >= 0) RefuseNonFinite(out.outliers.first_non_finite, tau0_s, o);
  ReportProgress("allan", 0.25);
  const std::vector<int64_t> ms = ChooseAveragingFactors(o, static_cast<int64_t>(n), tau0_s, &out.warnings);
  out.adev = Deviation(x, phase, n, tau0_s, out.outliers, ms, o);
  ReportProgress("allan", 0.7);
  out.fit = FitNoiseTerms(out.adev, o.rate_to_deg_h, o.fit);
  // Fewer than two fitted taus determine no term: refused, not answered
  // with a table of undetermined terms.
  if (out.fit.points < 2)
    throw Error(o.source, 0,
                "too few samples for the noise terms: " + std::to_string(n) + " samples give " +
                    std::to_string(out.fit.points) + " fitted tau" + (out.fit.points == 1 ? "" : "s") +
                    (o.fit.tau_min_s ? " from --tau-min" : "") + ", and the fit needs 2");
  out.check = CheckNoiseModel(out.adev, o.rate_to_deg_h, out.fit);
  JudgeModel(o, &out);
  if (!out.fit.alternative.empty()) out.notes.push_back(out.fit.alternative);
  ReportProgress("allan", 1.0);
  return out;
}

}  // namespace

AllanAnalysis AnalyseAllan(double* x, size_t n, double tau0_s, const AllanAnalysisOptions& o) {
  return Analyse(x, x, n, tau0_s, o);
}

AllanAnalysis AnalyseAllan(SeriesView rate, double tau0_s, const AllanAnalysisOptions& o) {
  Samples phase;
  ResizeLarge(&phase, rate.size() + 1);
  if (!o.clip_outliers_k) return Analyse(rate.data(), phase.data(), rate.size(), tau0_s, o);
  std::copy(rate.begin(), rate.end(), phase.begin());  // clipped in a copy, the phase then written over it
  return Analyse(phase.data(), phase.data(), rate.size(), tau0_s, o);
}

AllanAnalysis AnalyseAllan(Samples&& rate, double tau0_s, const AllanAnalysisOptions& options,
                           const std::vector<int64_t>& run_starts) {
  Samples x = std::move(rate);
  AllanAnalysis gaps;
  const size_t n = KeepLongestRun(&x, run_starts, tau0_s, &gaps);
  x.resize(n + 1);  // room for the phase's last point: within capacity, no copy
  AllanAnalysis out = AnalyseAllan(x.data(), n, tau0_s, options);
  out.notes.insert(out.notes.begin(), gaps.notes.begin(), gaps.notes.end());
  return out;
}

std::optional<AllanAnalysis> PredictAllanStation(const Plan& plan, const Spec& spec, uint64_t seed,
                                                 std::string* station) {
  const Station* longest = nullptr;
  for (const Station& st : plan.stations)
    if (st.allan && (!longest || st.duration_s > longest->duration_s)) longest = &st;
  if (!longest) return std::nullopt;
  Plan alone = plan;
  alone.stations.clear();
  // A station past kPredictedAllanSamples is simulated at a lower rate: the
  // long taus, which decide B, K and R, are the same in law; only the taus
  // below the new interval go, and N's sigma comes out larger (by at most
  // the square root of the rates' ratio: conservative). Plan design asks for
  // stations of 100 h, 3.6e7 samples at 100 Hz, at every step.
  const double samples = longest->duration_s * plan.sample_rate_hz;
  if (samples > kPredictedAllanSamples) alone.sample_rate_hz = kPredictedAllanSamples / longest->duration_s;
  alone.Append(*longest);
  SimulateOptions sim;
  sim.seed = seed;
  Observations obs = SimulateObservations(spec, alone, sim, ObservationOptions{});
  if (obs.allan.empty() || obs.allan[0].rate_deg_h.size() < 3) return std::nullopt;
  *station = longest->id;
  AllanAnalysisOptions options;
  options.source = "a simulated run of station " + longest->id;
  options.t_offset_s = longest->settle_s;
  AllanSamples& a = obs.allan[0];
  return AnalyseAllan(std::move(a.rate_deg_h), a.tau0_s, options, a.run_starts);
}

}  // namespace gyrocal
