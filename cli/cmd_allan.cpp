// gyrocal allan --data D --out A.csv [--taus octave|decade|all|t1,t2,...] [--station ID]
//               [--spec-out S.yaml] [--plot A.svg] [--S0-arcsec-per-pulse X] [--threads N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.h"
#include "calib/error.h"
#include "io/number.h"
#include "io/rate_series.h"
#include "calib/spec.h"
#include "report/allan_plot.h"
#include "cli/cli.h"
#include "estimators/allan.h"
#include "estimators/noise_fit.h"
#include "io/spec_io.h"

namespace gyrocal::cli {

namespace {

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

}  // namespace

int RunAllan(int argc, char** argv) {
  po::options_description desc("options");
  std::string data_path, out_path, taus = "octave", spec_out, plot_path, station;
  int threads = 2;
  desc.add_options()
      ("data", po::value(&data_path)->required(), "data CSV (one station, or choose one with --station)")
      ("out", po::value(&out_path)->required(), "Allan deviation table (CSV)")
      ("taus", po::value(&taus)->default_value("octave"), "octave, decade, all, or t1,t2,... in seconds")
      ("station", po::value(&station), "analyse this station of a campaign file")
      ("spec-out", po::value(&spec_out), "write the noise section to this spec (merged when it exists)")
      ("plot", po::value(&plot_path), "draw the Allan deviation to this SVG (needs gnuplot)")
      ("S0-arcsec-per-pulse", po::value<double>(), "pulse size for pulses data")
      ("threads", po::value(&threads)->default_value(2), "threads for the Allan passes");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal allan --data D --out A.csv [--taus octave|decade|all|t1,t2,...]", desc, &vm))
    return 0;
  TauSpacing spacing = TauSpacing::kList;
  std::vector<double> tau_list;
  if (taus == "octave") spacing = TauSpacing::kOctave;
  else if (taus == "decade") spacing = TauSpacing::kDecade;
  else if (taus == "all") spacing = TauSpacing::kAll;
  else tau_list = ParseTaus(taus);
  std::sort(tau_list.begin(), tau_list.end());  // the table, the fit and the plot go by tau
  std::optional<Spec> merge_into;
  if (!spec_out.empty() && std::filesystem::exists(spec_out)) merge_into = ReadSpec(spec_out);
  std::optional<double> S0;
  if (vm.count("S0-arcsec-per-pulse")) S0 = vm["S0-arcsec-per-pulse"].as<double>();

  RateSeries series = ReadRateSeries(data_path, station.empty() ? std::nullopt : std::optional<std::string>(station), S0);
  const int64_t n = static_cast<int64_t>(series.size);
  bool capped = false;
  const int64_t max_all = std::max<int64_t>(100, static_cast<int64_t>(kAllTausBudget / n));
  std::vector<int64_t> ms = AveragingFactors(spacing, n, series.tau0_s, tau_list, max_all, &capped);
  for (size_t i = 0; i < ms.size(); ++i)
    if (spacing == TauSpacing::kList && ms[i] > (n - 1) / 2)
      throw Error("--taus: " + FormatDouble(tau_list[i]) + " s is longer than half the run (" +
                  FormatDouble(n * series.tau0_s / 2) + " s)");
  if (capped)
    std::fprintf(stderr,
                 "gyrocal: warning: --taus all on %lld samples: stopping at m = %lld (tau = %g s); "
                 "use octave or a list for longer taus\n",
                 static_cast<long long>(n), static_cast<long long>(max_all), max_all * series.tau0_s);
  // The phase is written over the rates (8 bytes a sample).
  RateToPhaseInPlace(series.samples(), series.size, series.tau0_s);
  const SeriesView phase(series.samples(), series.size + 1);
  const std::vector<AdevPoint> adev = AllanDeviation(phase, series.tau0_s, ms, threads);
  if (adev.empty()) throw Error(data_path, 0, "no Allan deviation could be computed");
  bool all_zero = true;
  for (const auto& p : adev) all_zero = all_zero && p.adev == 0;
  if (all_zero) throw Error(data_path, 0, "the rate is constant: its Allan deviation is zero at every tau");

  std::string table = "tau_s,adev_" + series.unit + ",adev_lo_" + series.unit + ",adev_hi_" + series.unit +
                      ",clusters,edf,noise_alpha\n";
  for (const auto& p : adev) {
    AppendDouble(&table, p.tau_s);
    table += ',';
    AppendDouble(&table, p.adev);
    table += ',';
    AppendDouble(&table, p.adev_lo);
    table += ',';
    AppendDouble(&table, p.adev_hi);
    table += ',' + std::to_string(p.clusters) + ',';
    AppendDouble(&table, p.edf);
    table += ',' + std::to_string(p.alpha) + '\n';
  }
  const NoiseFitResult fit = FitNoiseTerms(adev, series.to_deg_h);
  std::string spec_text;
  if (!spec_out.empty()) {
    Spec spec;
    if (merge_into) {
      spec = *merge_into;
    } else {
      for (auto& p : spec.parameters) p.undetermined = true;  // this run says nothing about them
    }
    ApplyNoiseFit(fit, "gyrocal allan " + data_path + (station.empty() ? "" : " station " + station), &spec);
    spec_text = SpecToText(spec, SpecFormat::kYaml);
  }
  std::string plot_why;
  std::string plot_svg_note;
  // Outputs: all or nothing for the table and spec; the plot after them.
  WriteFileAtomic(out_path, table);
  if (!spec_out.empty()) WriteFileAtomic(spec_out, spec_text);
  if (!plot_path.empty() &&
      !PlotAllan(adev, series.to_deg_h, fit, "Allan deviation: " + data_path + (station.empty() ? "" : " / " + station),
                 plot_path, &plot_why))
    std::fprintf(stderr, "gyrocal: %s\n", plot_why.c_str());

  // The terms.
  std::printf("%-20s %14s %12s  %-16s %s\n", "noise term", "value", "1-sigma", "unit", "tau range [s]");
  std::string absent;
  for (int k = 0; k < kNoiseSize; ++k) {
    const NoiseTermEstimate& t = fit.terms[k];
    if (!t.detected) {
      absent += std::string(absent.empty() ? "" : ", ") + kNoise[k].key;
      continue;
    }
    std::printf("%-20s %14.5g %12.3g  %-16s %g .. %g\n", kNoise[k].key, t.value, t.sigma, kNoise[k].unit, t.tau_lo_s,
                t.tau_hi_s);
  }
  if (!absent.empty()) std::printf("not detected: %s\n", absent.c_str());
  std::printf("Annex C read-outs: N (-1/2 line at 1 h) %s deg/sqrt(h), K (+1/2 line at 3 h) %s deg/h/sqrt(h), "
              "B (minimum / 0.664) %.4g deg/h\n",
              fit.N_slope_deg_rt_h ? FormatDouble(*fit.N_slope_deg_rt_h).c_str() : "no -1/2 region",
              fit.K_slope_deg_h_rt_h ? FormatDouble(*fit.K_slope_deg_h_rt_h).c_str() : "no +1/2 region",
              fit.B_floor_deg_h);
  std::fprintf(stderr, "gyrocal: wrote %s (%zu taus, tau0 = %g s, %lld samples)\n", out_path.c_str(), adev.size(),
               series.tau0_s, static_cast<long long>(n));
  return 0;
}

}  // namespace gyrocal::cli
