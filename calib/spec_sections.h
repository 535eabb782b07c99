// spec_sections.h: the sections a fit adds to a spec (DESIGN §4): fit
// quality with per-station residuals, the covariance, the IEEE 952
// scale-factor figures and the provenance. Values in memory; their file
// form (same keys, same order) is in io/spec_io.cpp.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "calib/params.h"

namespace gyrocal {

// What a station's samples hold that a fit must not rest on silently.
struct StationFaults {
  int64_t outliers = 0;                 // samples beyond outlier_k robust sigmas
  double outlier_k = 0;
  int64_t clipped = 0;                  // of those, clipped (clip_outliers_k)
  std::vector<double> outlier_times_s;  // the first few, from the station's start
  double largest_outlier_sigmas = 0;
  // Spans without samples, from the station's start: gaps in the data
  // longer than a fit bridges, and the spans excluded.
  std::vector<std::array<double, 2>> gaps_s, excluded_s;
  // Spans where every gyro column of a triad's log repeats its last sample
  // (a frozen stream, calib/frozen.h), from the station's start.
  std::vector<std::array<double, 2>> frozen_s;
  bool excluded = false;                // the whole station left out
  bool Any() const {
    return outliers > 0 || !gaps_s.empty() || !excluded_s.empty() || !frozen_s.empty() || excluded;
  }
};

// One station's residual: measured - model, sample-weighted over its bins.
struct StationFitRow {
  std::string id;
  int bins = 0;
  double residual_deg_h = 0;
  double normalized = 0;            // residual / its 1-sigma
  double table_rate_deg_s = 0;      // the plan's
  double temp_C = 0;                // mean over its bins
  double reference_rate_deg_h = 0;  // mean case rate about the nominal IRA axis
  double model_bias_deg_h = 0;      // E + D_F of the fitted model at its temperature
  bool rate_table = false;          // IRA along the table axis, non-zero rate
  int64_t missing_samples = 0;      // dropped samples the fit bridged
  StationFaults faults;             // outliers, gaps and exclusions in its data
  // The temperatures its bins covered, [lowest, highest] degC (each bin's
  // line, mean -/+ sqrt(3) times its RMS spread), when they moved; and the
  // mean temperature rate over its bins (degC/min).
  std::optional<std::array<double, 2>> temp_span_C;
  double temp_rate_C_per_min = 0;
  // A station whose temperature moved, in up to kTempSegments runs of
  // consecutive bins: each run's residual with its 1-sigma, so residuals
  // can be read against temperature and its rate within a ramp.
  struct TempSegment {
    int bins = 0;
    double temp_C = 0, temp_rate_C_per_min = 0, residual_deg_h = 0, sigma_deg_h = 0;
  };
  std::vector<TempSegment> temp_segments;
};
inline constexpr int kTempSegments = 8;

// The fit of one run.
struct RunFitSummary {
  int residuals = 0;
  int parameters_estimated = 0;
  double chi2 = 0;
  int dof = 0;
  double residual_rms_whitened = 0;
  double sigma_scale = 1.0;  // inflation applied to every sigma
  std::string noise_model;   // what weighed the residuals
  std::string loss;          // none, huber or cauchy
  std::optional<double> loss_scale_sigma;
  std::string solver;        // Ceres' brief report
  std::vector<StationFitRow> stations;
  std::optional<std::vector<std::string>> downweighted_stations;  // with a robust loss
  // Of one run among several: its data file and its own estimates.
  std::string data;
  std::optional<std::array<Estimate, kParams.size()>> parameters;
  std::optional<double> Chi2PerDof() const {
    return dof > 0 ? std::optional<double>(chi2 / dof) : std::nullopt;
  }
};

struct FitSection {
  int runs = 1;
  std::vector<RunFitSummary> per_run;  // one entry for a single run
  std::string noise_section;           // where the spec's noise terms came from
  // Two or more runs: the standard deviation of their estimates.
  std::optional<double> bias_repeatability_deg_h, eps_K_repeatability_ppm;
  std::string combination;  // how the runs were combined
  std::string term_selection;  // how the optional terms were chosen
  // What a reader of the spec must know about the data behind it (a
  // reference taken from the data, a quantity the data lacked).
  std::vector<std::string> notes;
  const RunFitSummary* First() const { return per_run.empty() ? nullptr : &per_run.front(); }
};

struct CovarianceSection {
  std::vector<std::string> parameters;  // spec keys, the matrix's order
  Eigen::MatrixXd matrix;               // products of the parameters' file units
};

// A figure with its 1-sigma, or, for a maximum, its noise floor; or
// undetermined with the reason.
struct Ieee952Figure {
  bool undetermined = false;
  std::string why;
  double value = 0;
  std::optional<double> sigma;
  std::optional<double> noise_floor;  // what noise alone makes of the figure (1-sigma scale)
  std::string unit, note;
  // A maximum of n deviations of pure noise stays under 3 floors: such a
  // figure shows no more than the noise.
  bool WithinNoise() const { return noise_floor && value < 3.0 * *noise_floor; }
  static Ieee952Figure Undetermined(std::string why) {
    Ieee952Figure f;
    f.undetermined = true;
    f.why = std::move(why);
    return f;
  }
};

struct Ieee952Section {
  bool undetermined = false;  // no rate-table stations to make them from
  std::string why;
  int rate_table_stations = 0;
  Ieee952Figure scale_factor, scale_factor_error_ppm;  // about IRA (the line's input)
  // K in the instrument's own unit (mV/(deg/s)): the import's nominal scale
  // times the line's K; none when the data were not scaled on import.
  std::optional<Ieee952Figure> scale_factor_instrument;
  double line_bias_deg_h = 0;
  // eps_K (about IA) and the error about IRA differ by the cos loss of the
  // misalignment, 1e6 (1/cos theta - 1): stated with them.
  std::optional<double> cos_loss_ppm, theta_mrad;
  Ieee952Figure nonlinearity_ppm;           // one least-squares line through both signs (IEEE 952)
  Ieee952Figure nonlinearity_separate_ppm;  // a line per sign: the asymmetry taken out
  Ieee952Figure asymmetry_ppm;
};

// How a canonical data file was made from a lab's own logs (gyrocal
// import): written in that file's comments, carried into the spec's
// provenance.
struct ImportRecord {
  struct RawFile {
    std::string file, sha256;
    int64_t rows = 0;
  };
  std::vector<RawFile> raw;
  std::string columns;  // canonical=source, as --columns gave them
  // The output's nominal scale factor (--scale), in the source's unit per
  // input unit (10 mV/(deg/s)), and the source's reading at zero input.
  std::optional<double> output_scale;
  std::string output_scale_unit;
  double output_zero = 0;
  std::string syntax;  // the delimiter, decimal mark and header line read
};

struct ProvenanceSection {
  struct DataFile {
    std::string file, sha256;
    int64_t rows = 0;
    std::optional<ImportRecord> imported;  // the file came from gyrocal import
    // The plan station this file alone holds (its own log, the plan's
    // `data:`); empty for a run of the plan.
    std::string station;
  };
  std::string plan;
  std::vector<DataFile> data;
  std::string nominal;  // empty: none
  std::string gyrocal_version, command, time_utc;  // time_utc: when the fit ran
  // When the data were taken (ISO 8601), and where that came from: the
  // data's earliest absolute timestamp, --test-date, or not given (empty).
  std::string test_date, test_date_source;
  // The unit's lot as the fit was given it (fit --db D --lot L); empty:
  // none. The registry takes it when `fleet add` is given no --lot.
  std::string lot;
  // Every change made to the data before the fit: clipping, exclusions.
  std::vector<std::string> data_edits;
};

}  // namespace gyrocal
