// allan_analysis.h: the one path from a static rate series to its noise
// terms, which `gyrocal allan`, the fit's allan station and the bindings
// all take:
//   1. the longest contiguous run, when gaps cut the series;
//   2. the outlier scan (calib/outliers.h), clipped at K when asked;
//   3. the overlapping Allan deviation at the chosen taus (allan.h);
//   4. the noise terms (noise_fit.h) and the model against the data, tau by
//      tau: a model that misses beyond twice its 68% bounds is named, and
//      its sigmas are inflated by sqrt(chi2/dof).
// What a reader must know (outliers, clipping, runs, misfit) comes back as
// warnings (for stderr) and notes (for the spec's noise source).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "calib/outliers.h"
#include "calib/samples.h"
#include "estimators/allan.h"
#include "estimators/noise_fit.h"

namespace gyrocal {

// More threads than this are refused (AllanAnalysisOptions::IsValid).
inline constexpr int kMaxAllanThreads = 256;

struct AllanAnalysisOptions {
  TauSpacing spacing = TauSpacing::kOctave;
  std::vector<double> tau_list_s;           // for kList
  std::optional<double> clip_outliers_k;    // clip beyond K robust sigmas; none: warn at 10
  NoiseFitOptions fit;
  int threads = 2;  // 1 to kMaxAllanThreads
  std::string unit = "deg_h";               // of the series, for messages
  double rate_to_deg_h = 1.0;               // from the series' unit
  std::string source;                       // what the series is, for messages (a file, a station)
  double t_offset_s = 0;                    // the series' first sample from the station's start (messages)
  bool IsValid(std::string* why) const;
};

struct AllanAnalysis {
  double tau0_s = 0;
  int64_t samples = 0;      // analysed
  OutlierScan outliers;     // indices into the analysed run
  std::vector<AdevPoint> adev;
  NoiseFitResult fit;       // sigmas inflated when the model misses the data
  NoiseModelCheck check;
  double sigma_inflation = 1.0;
  std::vector<std::string> warnings;  // for stderr, one line each
  std::vector<std::string> notes;     // for the spec's noise source
  // "SOURCE (note; note)", the spec's noise source.
  std::string SourceText(const std::string& source) const;
};

// rate: the series in options.unit, written over (clipped, then its phase).
// run_starts: where a contiguous run begins after a gap (0 implied). Throws
// Error when no deviation can be computed or the rate is constant.
AllanAnalysis AnalyseAllan(Samples&& rate, double tau0_s, const AllanAnalysisOptions& options,
                           const std::vector<int64_t>& run_starts = {});
// The same over x[0..n) with room for one more element at x[n] (the phase's
// last point), without a copy.
AllanAnalysis AnalyseAllan(double* x, size_t n, double tau0_s, const AllanAnalysisOptions& options);
// The same over a series held elsewhere, only read: the phase goes to a
// buffer of its own (a clip, when asked, to a copy that the phase is then
// written over).
AllanAnalysis AnalyseAllan(SeriesView rate, double tau0_s, const AllanAnalysisOptions& options);

// The spec of a noise analysis: merged into `existing` when given, else a
// spec whose parameters this series says nothing about; the noise section
// from the analysis, its source naming the series and the analysis' notes.
struct Spec;
Spec NoiseSpec(const AllanAnalysis& analysis, const std::optional<Spec>& existing, const std::string& source);

// What the plan's longest `allan: true` station would give of the spec's
// noise: one run of it simulated (seeded) and analysed as a fit analyses
// its allan station. Its id in *station; none without such a station.
struct Plan;
// The most samples PredictAllanStation simulates of a station (see there).
inline constexpr double kPredictedAllanSamples = 2e6;
std::optional<AllanAnalysis> PredictAllanStation(const Plan& plan, const Spec& spec, uint64_t seed,
                                                 std::string* station);

// The averaging factors of a tau choice for n samples: a list must fit in
// half the run; `all` is capped at a cost budget (with a warning added).
std::vector<int64_t> ChooseAveragingFactors(const AllanAnalysisOptions& options, int64_t n, double tau0_s,
                                            std::vector<std::string>* warnings);

}  // namespace gyrocal
