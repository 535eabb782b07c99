// gyrocal allan --data D --out A.csv [--taus octave|decade|all|t1,t2,...] [--station ID]
//               [--spec-out S.yaml] [--plot A.svg] [--S0-arcsec-per-pulse X] [--threads N]
//               [--clip-outliers K] [--tau-min S] [--gyro x|y|z]
// Reads the series, runs the one Allan analysis (estimators/allan_analysis.h)
// and prints and writes what it found.
#include <cstdio>
#include <filesystem>

#include "calib/error.h"
#include "calib/spec.h"
#include "cli.h"
#include "estimators/allan_analysis.h"
#include "io/atomic_file.h"
#include "io/rate_series.h"
#include "io/spec_io.h"
#include "report/allan_plot.h"
#include "report/noise_table.h"

namespace gyrocal::cli {

int RunAllan(int argc, char** argv) {
  po::options_description desc("options");
  std::string data_path, out_path, taus = "octave", spec_out, plot_path, station, gyro;
  desc.add_options()
      ("data", po::value(&data_path)->required(), "data CSV (one station, or choose one with --station)")
      ("out", po::value(&out_path)->required(), "Allan deviation table (CSV)")
      ("taus", po::value(&taus)->default_value("octave"), "octave, decade, all, or t1,t2,... in seconds")
      ("station", po::value(&station), "analyse this station of a campaign file")
      ("gyro", po::value(&gyro), "x, y or z: this gyro of a triad's log (its rate_x_deg_s, ... column)")
      ("spec-out", po::value(&spec_out), "write the noise section to this spec (merged when it exists)")
      ("plot", po::value(&plot_path), "draw the Allan deviation to this SVG (needs gnuplot)")
      ("S0-arcsec-per-pulse", po::value<double>(), "pulse size for pulses data")
      ("threads", po::value<int>()->default_value(2), "threads for the Allan passes")
      ("clip-outliers", po::value<double>(), "set samples beyond K robust sigmas (MAD) of their local line to that line")
      ("time-unit", po::value<std::string>(),
       "s, ms, us or ns: what the time_s column holds, where its stamps leave it in doubt")
      ("tau-min", po::value<double>(),
       "fit the noise terms from this tau up (s), instead of leaving out the sensor-filter region found");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal allan --data D --out A.csv [--taus octave|decade|all|t1,t2,...]", desc, &vm))
    return 0;
  AllanAnalysisOptions options;
  ParseTauChoice(taus, &options.spacing, &options.tau_list_s);  // a bad list before any reading
  options.threads = vm["threads"].as<int>();
  if (vm.count("clip-outliers")) options.clip_outliers_k = vm["clip-outliers"].as<double>();
  if (vm.count("tau-min")) options.fit.tau_min_s = vm["tau-min"].as<double>();
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  if (vm.count("gyro") && gyro != "x" && gyro != "y" && gyro != "z")
    throw Error("--gyro " + QuotedField(gyro) + ": must be x, y or z (a triad's gyro); nothing written");
  std::optional<Spec> merge_into;
  if (!spec_out.empty() && std::filesystem::is_regular_file(spec_out)) merge_into = ReadSpec(spec_out);  // not a device
  std::optional<double> S0;
  if (vm.count("S0-arcsec-per-pulse")) S0 = vm["S0-arcsec-per-pulse"].as<double>();
  const std::string where = data_path + (gyro.empty() ? "" : " gyro " + gyro) + (station.empty() ? "" : " station " + station);

  std::optional<double> time_per_s;
  if (vm.count("time-unit")) time_per_s = ParseTimeUnit(vm["time-unit"].as<std::string>());
  RateSeries series = ReadRateSeries(data_path, station.empty() ? std::nullopt : std::optional<std::string>(station),
                                     S0, kRatePieceBytes, time_per_s, gyro);
  options.unit = series.unit;
  options.rate_to_deg_h = series.to_deg_h;
  options.source = data_path;
  AllanAnalysis a = AnalyseAllan(series.mutable_rate(), series.size(), series.tau0_s, options);
  if (series.bridged_samples > 0)
    a.notes.insert(a.notes.begin(), std::to_string(series.bridged_samples) +
                                        " missing samples bridged by linear interpolation");
  for (const std::string& w : a.warnings) std::fprintf(stderr, "gyrocal: warning: %s\n", w.c_str());
  if (series.bridged_samples > 0) std::fprintf(stderr, "gyrocal: note: %s\n", a.notes.front().c_str());
  if (!a.fit.excluded_why.empty()) std::fprintf(stderr, "gyrocal: note: %s\n", a.fit.excluded_why.c_str());
  // Outputs: all or nothing for the table and spec; the plot after them.
  const std::string spec_text =
      spec_out.empty() ? "" : SpecToText(NoiseSpec(a, merge_into, "gyrocal allan " + where), SpecFormat::kYaml);
  WriteFileAtomic(out_path, AllanTableText(a.adev, series.unit));
  if (!spec_out.empty()) WriteFileAtomic(spec_out, spec_text);
  const std::string title = "Allan deviation: " + where;
  // A plot asked for and not drawn fails the run: its outputs come together or not at all.
  if (!plot_path.empty() && !PlotAllan(a.adev, series.to_deg_h, a.fit, title, plot_path, &why))
    throw Error(plot_path, 0, why + "; nothing written");
  std::fputs(NoiseTermTable(a.fit).c_str(), stdout);
  std::printf("%s\n", FittedRangeText(a.fit).c_str());
  std::fputs(NoiseModelCheckTable(a.check).c_str(), stdout);
  SayWritten("gyrocal: wrote %s (%zu taus, tau0 = %g s, %lld samples)\n", out_path.c_str(), a.adev.size(),
               series.tau0_s, static_cast<long long>(a.samples));
  return 0;
}

}  // namespace gyrocal::cli
