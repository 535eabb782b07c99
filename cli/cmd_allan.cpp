// gyrocal allan --data D --out A.csv [--taus octave|decade|all|t1,t2,...] [--station ID]
//               [--spec-out S.yaml] [--plot A.svg] [--S0-arcsec-per-pulse X] [--threads N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "io/allan_table.h"
#include "io/atomic_file.h"
#include "calib/error.h"
#include "io/number.h"
#include "io/rate_series.h"
#include "calib/spec.h"
#include "report/allan_plot.h"
#include "report/noise_table.h"
#include "calib/outliers.h"
#include "cli.h"
#include "estimators/allan.h"
#include "estimators/noise_fit.h"
#include "io/spec_io.h"

namespace gyrocal::cli {

namespace {

constexpr double kOutlierWarnSigmas = 10.0;

// --taus all stops where the passes would cost more than this many terms in
// all (about two seconds here), but not before m = 100.
constexpr double kAllTausBudget = 2e10;

std::vector<double> ParseTaus(const std::string& text) {
  std::vector<double> taus;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double t;
    if (!ParseDouble(item, &t) || !(t > 0) || !std::isfinite(t))
      throw Error("--taus: '" + item + "' is not a positive number of seconds");
    taus.push_back(t);
  }
  if (taus.empty()) throw Error("--taus: no taus given");
  return taus;
}

// The averaging factors of the --taus choice for n samples: a list must fit
// in half the run; `all` is capped by the budget, with a warning.
std::vector<int64_t> ChooseFactors(const std::string& taus, int64_t n, double tau0_s) {
  TauSpacing spacing = TauSpacing::kList;
  std::vector<double> tau_list;
  if (taus == "octave") spacing = TauSpacing::kOctave;
  else if (taus == "decade") spacing = TauSpacing::kDecade;
  else if (taus == "all") spacing = TauSpacing::kAll;
  else tau_list = ParseTaus(taus);
  std::sort(tau_list.begin(), tau_list.end());  // the table, the fit and the plot go by tau
  bool capped = false;
  const int64_t max_all = std::max<int64_t>(100, static_cast<int64_t>(kAllTausBudget / n));
  std::vector<int64_t> ms = AveragingFactors(spacing, n, tau0_s, tau_list, max_all, &capped);
  for (size_t i = 0; i < ms.size(); ++i)
    if (spacing == TauSpacing::kList && ms[i] > (n - 1) / 2)
      throw Error("--taus: " + MessageNumber(tau_list[i]) + " s is longer than half the run (" +
                  MessageNumber(n * tau0_s / 2) + " s)");
  if (capped)
    std::fprintf(stderr,
                 "gyrocal: warning: --taus all on %lld samples: stopping at m = %lld (tau = %g s); "
                 "use octave or a list for longer taus\n",
                 static_cast<long long>(n), static_cast<long long>(max_all), max_all * tau0_s);
  return ms;
}

// Outliers: counted at 10 robust sigmas and warned of, with the first
// ones' times; with clip_k, clipped at that many. Returns what the spec's
// note says (empty when nothing was clipped).
std::string CheckOutliers(RateSeries* series, std::optional<double> clip_k) {
  const double k = clip_k.value_or(kOutlierWarnSigmas);
  const OutlierScan scan = FindOutliers(series->rate().data(), series->size(), k);
  if (scan.count == 0) return "";
  std::string when;
  for (int64_t i : scan.first) when += (when.empty() ? "" : ", ") + MessageNumber(i * series->tau0_s);
  std::fprintf(stderr,
               "gyrocal: warning: %lld samples lie beyond %g robust sigmas (MAD, %s %s) of the median rate, the "
               "first at t = %s s from the series' start%s\n",
               static_cast<long long>(scan.count), k, MessageNumber(scan.robust_sigma).c_str(), series->unit.c_str(),
               when.c_str(), clip_k ? ": clipped" : "; --clip-outliers K clips them at K robust sigmas");
  if (!clip_k) return "";
  const int64_t clipped = ClipOutliers(scan, series->mutable_rate(), series->size());
  return std::to_string(clipped) + " outlier samples clipped at " + MessageNumber(k) + " robust sigmas";
}

// A model that misses the data is never silent: the taus it misses beyond
// twice their 68% bounds are named on stderr, and its sigmas are inflated by
// sqrt(chi2/dof) when that exceeds 1. Returns the spec's note (empty when
// the model meets the data).
std::string JudgeModel(const NoiseModelCheck& check, NoiseFitResult* fit) {
  if (check.missed == 0) return "";
  const double inflate = std::max(1.0, std::sqrt(check.chi2_per_dof.value_or(1.0)));
  for (Estimate& e : fit->terms)
    if (e.sigma) *e.sigma *= inflate;
  std::fprintf(stderr,
               "gyrocal: warning: the noise model misses the data beyond twice its 68%% bounds at %d of %zu taus: "
               "%s; sigmas inflated by %.3g (sqrt(chi2/dof))\n",
               check.missed, check.taus.size(), check.MissedText().c_str(), inflate);
  return "the model misses the data at " + std::to_string(check.missed) + " of " + std::to_string(check.taus.size()) +
         " taus (" + check.MissedText() + "); sigmas inflated by " + MessageNumber(inflate);
}

// The deviation of the series at the factors; the phase is written over the
// rates. Refuses a constant rate.
std::vector<AdevPoint> Deviation(RateSeries* series, const std::vector<int64_t>& ms, int threads,
                                 const std::string& data_path) {
  const SeriesView phase = series->RatesToPhase();
  const std::vector<AdevPoint> adev = AllanDeviation(phase, series->tau0_s, ms, threads);
  if (adev.empty()) throw Error(data_path, 0, "no Allan deviation could be computed");
  bool all_zero = true;
  for (const auto& p : adev) all_zero = all_zero && p.adev == 0;
  if (all_zero) throw Error(data_path, 0, "the rate is constant: its Allan deviation is zero at every tau");
  return adev;
}

std::string TableText(const std::vector<AdevPoint>& adev, const std::string& unit) {
  std::vector<AllanTableRow> rows;
  for (const auto& p : adev) rows.push_back({p.tau_s, p.adev, p.adev_lo, p.adev_hi, p.clusters, p.edf, p.alpha});
  return AllanTableCsv(rows, unit);
}

// The spec with the identified noise section: merged into `existing` when
// given, else a spec whose parameters this run says nothing about.
std::string NoiseSpecText(const NoiseFitResult& fit, const std::optional<Spec>& existing, const std::string& source) {
  Spec spec;
  if (existing) {
    spec = *existing;
  } else {
    for (auto& p : spec.parameters) p.undetermined = true;
  }
  ApplyNoiseFit(fit, source, &spec);
  return SpecToText(spec, SpecFormat::kYaml);
}

}  // namespace

int RunAllan(int argc, char** argv) {
  po::options_description desc("options");
  std::string data_path, out_path, taus = "octave", spec_out, plot_path, station;
  std::optional<double> clip_k;
  int threads = 2;
  desc.add_options()
      ("data", po::value(&data_path)->required(), "data CSV (one station, or choose one with --station)")
      ("out", po::value(&out_path)->required(), "Allan deviation table (CSV)")
      ("taus", po::value(&taus)->default_value("octave"), "octave, decade, all, or t1,t2,... in seconds")
      ("station", po::value(&station), "analyse this station of a campaign file")
      ("spec-out", po::value(&spec_out), "write the noise section to this spec (merged when it exists)")
      ("plot", po::value(&plot_path), "draw the Allan deviation to this SVG (needs gnuplot)")
      ("S0-arcsec-per-pulse", po::value<double>(), "pulse size for pulses data")
      ("threads", po::value(&threads)->default_value(2), "threads for the Allan passes")
      ("clip-outliers", po::value<double>(), "clip samples beyond K robust sigmas (MAD) of the median rate")
      ("tau-min", po::value<double>(),
       "fit the noise terms from this tau up (s), instead of leaving out the sensor-filter region found");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal allan --data D --out A.csv [--taus octave|decade|all|t1,t2,...]", desc, &vm))
    return 0;
  if (taus != "octave" && taus != "decade" && taus != "all") ParseTaus(taus);  // a bad list before any reading
  std::optional<Spec> merge_into;
  if (!spec_out.empty() && std::filesystem::exists(spec_out)) merge_into = ReadSpec(spec_out);
  std::optional<double> S0;
  if (vm.count("S0-arcsec-per-pulse")) S0 = vm["S0-arcsec-per-pulse"].as<double>();
  if (vm.count("clip-outliers")) clip_k = vm["clip-outliers"].as<double>();
  if (clip_k && !(*clip_k > 0)) throw Error("--clip-outliers: K must be positive");
  NoiseFitOptions fit_options;
  if (vm.count("tau-min")) fit_options.tau_min_s = vm["tau-min"].as<double>();
  if (fit_options.tau_min_s && !(*fit_options.tau_min_s > 0)) throw Error("--tau-min: must be positive (s)");
  const std::string where = data_path + (station.empty() ? "" : " station " + station);

  RateSeries series = ReadRateSeries(data_path, station.empty() ? std::nullopt : std::optional<std::string>(station), S0);
  const int64_t n = static_cast<int64_t>(series.size());
  if (series.bridged_samples > 0)
    std::fprintf(stderr, "gyrocal: note: %lld missing samples bridged by linear interpolation\n",
                 static_cast<long long>(series.bridged_samples));
  const std::string clipped = CheckOutliers(&series, clip_k);
  const std::string source = "gyrocal allan " + where +
                             (series.bridged_samples > 0 ? " (" + std::to_string(series.bridged_samples) +
                                                               " missing samples bridged by linear interpolation)"
                                                         : "") +
                             (clipped.empty() ? "" : " (" + clipped + ")");
  const std::vector<AdevPoint> adev = Deviation(&series, ChooseFactors(taus, n, series.tau0_s), threads, data_path);
  NoiseFitResult fit = FitNoiseTerms(adev, series.to_deg_h, fit_options);
  const NoiseModelCheck check = CheckNoiseModel(adev, series.to_deg_h, fit);
  const std::string misfit = JudgeModel(check, &fit);
  if (!fit.excluded_why.empty()) std::fprintf(stderr, "gyrocal: note: %s\n", fit.excluded_why.c_str());
  // Outputs: all or nothing for the table and spec; the plot after them.
  const std::string range = FittedRangeText(fit);
  const std::string spec_text =
      spec_out.empty() ? "" : NoiseSpecText(fit, merge_into, source + (misfit.empty() ? "" : "; " + misfit));
  WriteFileAtomic(out_path, TableText(adev, series.unit));
  if (!spec_out.empty()) WriteFileAtomic(spec_out, spec_text);
  std::string plot_why;
  if (!plot_path.empty() &&
      !PlotAllan(adev, series.to_deg_h, fit, "Allan deviation: " + data_path + (station.empty() ? "" : " / " + station),
                 plot_path, &plot_why))
    std::fprintf(stderr, "gyrocal: %s\n", plot_why.c_str());
  std::fputs(NoiseTermTable(fit).c_str(), stdout);
  std::printf("%s\n", range.c_str());
  std::fputs(NoiseModelCheckTable(check).c_str(), stdout);
  std::fprintf(stderr, "gyrocal: wrote %s (%zu taus, tau0 = %g s, %lld samples)\n", out_path.c_str(), adev.size(),
               series.tau0_s, static_cast<long long>(n));
  return 0;
}

}  // namespace gyrocal::cli
