// observations.h: test data reduced to station and bin means, streamed.
//
// A fit never keeps the samples: each row goes into the accumulator of its
// station's current bin (sums of the rate, its successive differences, time
// and temperature). For a constant-temperature station the bin mean is a
// sufficient statistic of the model; a station whose temperature moves is cut
// into bins of `bin_s` so that T and dT/dt are modelled bin by bin.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "calib/frozen.h"
#include "calib/plan.h"
#include "calib/samples.h"
#include "calib/spec_sections.h"

namespace gyrocal {

// One observation: the mean gyro output over a run of consecutive samples of
// one station, and what the model needs to predict it.
struct Bin {
  int station = 0;                  // index into Plan::stations
  int64_t samples = 0;              // samples used
  double t_start_s = 0;             // time of the first sample used (data time)
  double duration_s = 0;            // samples / sample rate
  Eigen::Vector3d omega_RA_deg_h;   // exact mean of the case rate over the samples used
  // Exact means of the specific force (case axes, g) and of its products
  // (ModelConditions' order) over the samples used.
  Eigen::Vector3d f_RA_g = Eigen::Vector3d::Zero();
  std::array<double, 6> ff_RA_g2{};
  double mean_output_deg_h = 0;     // measured mean (0 for a predicted bin)
  // White-noise variance of one sample, from successive differences
  // (half the mean squared difference): insensitive to slow signals.
  double sample_var_deg_h2 = 0;
  // Temperature over the bin, as a least-squares line in time: its mean, the
  // RMS spread of the line about its mean over the samples, and its slope.
  double temp_mean_C = 0;
  double temp_spread_C = 0;
  double dTdt_C_per_min = 0;
  // The measured table rate over the bin's samples, when the data has one
  // (table_rate_deg_s): omega_RA_deg_h then rests on it, not on the plan's.
  std::optional<double> table_rate_deg_s;
  // The chamber's temperature over the bin, when the data has a second
  // column temp_chamber_C beside the gyro's temp_C: its least-squares line's
  // mean and slope (NaN mean: no such column).
  double chamber_mean_C = std::numeric_limits<double>::quiet_NaN();
  double chamber_dTdt_C_per_min = 0;
  bool HasChamber() const { return !std::isnan(chamber_mean_C); }
};

struct ObservationOptions {
  double bin_s = 60.0;               // bin length where the temperature moves
  // Predicted bins only (PredictedBins): each sample of the plan stands for
  // this many at a rate as many times higher, whose table angles the
  // kinematics' means are taken over (plan design's coarse samples: a bin's
  // means as the plan's own rate gives them, a turning table's too).
  int64_t kinematic_substeps = 1;
  double temp_constant_C = 0.2;      // a station whose measured temperature line moves
                                     // less than this is one bin
  // Samples beyond this many robust sigmas of their block's line
  // (calib/outliers.h) are clipped to it; none: counted at 10 and warned of.
  std::optional<double> clip_outliers_k;
  // Stations and spans left out (the plan's fit.exclude and --exclude).
  std::vector<StationExclusion> exclude;
  // One gyro of a triad's data: "x", "y" or "z" (its rate_x_... column);
  // empty for a single gyro's.
  std::string axis;
  // Whether the reading shows its progress (a terminal's line, the progress
  // hook); off for the passes a triad reads beside its first gyro's.
  bool report_progress = true;
  // The id of the station whose own log (the plan's `data:`) is read, the
  // others then absent; empty: the main log, which holds every station but
  // those with their own log.
  std::string own_log_station;
  bool IsValid(std::string* why) const;
};

// The samples of a plan station marked `allan: true` (after its settle
// time), kept for the Allan analysis of its noise.
struct AllanSamples {
  int station = 0;
  double tau0_s = 0;
  Samples rate_deg_h;
  // Where a contiguous run starts after a gap or an excluded span (indices
  // into rate_deg_h; the first run's 0 is implied).
  std::vector<int64_t> run_starts;
  // The station's own log (the plan's `data:`) when the samples came from
  // it, not from the run's file: its path, SHA-256 and rows; empty else.
  std::string data_path, sha256;
  int64_t rows = 0;
};

// The observations of one data file.
struct Observations {
  std::string data_path;
  std::string sha256;                // of the whole file
  std::optional<ImportRecord> imported;  // the logs it was imported from (its comments say)
  int64_t rows = 0;
  double first_time_s = 0;           // the first row's time_s (absolute when the data are in Unix time)
  bool had_temperature = false;
  // A temp_chamber_C column beside temp_C (the bins carry its lines), and
  // the header's line, which a refusal of the two columns names.
  bool had_chamber_temperature = false;
  int64_t header_line = 0;
  bool had_table_rate = false;       // measured table rates are the reference
  std::vector<int64_t> missing_samples;  // per plan station: dropped samples bridged
  std::vector<StationFaults> faults;     // per plan station
  // The output column's runs of repeats (calib/frozen.h), matched across a
  // triad's gyros into faults' frozen_s.
  std::vector<RepeatSpan> repeats;
  std::vector<Bin> bins;             // in time order
  std::vector<AllanSamples> allan;   // one per `allan: true` station
};

// Adds an (empty) AllanSamples to obs for each `allan: true` station of the
// plan; returns, per plan station, its index in obs->allan or -1.
std::vector<int> AddAllanStations(const Plan& plan, Observations* obs);

// The bins the plan would give (setpoint temperatures, no measured means):
// the same cutting as ReadObservations, for plan checks. A station with its
// own log (data:) gives none: a fit takes only its noise from it.
std::vector<Bin> PredictedBins(const Plan& plan, const ObservationOptions& options);

}  // namespace gyrocal
