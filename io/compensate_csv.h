// compensate.h: raw output -> compensated rate, streaming (DESIGN §1):
//   I_hat = (1 + 1e-6 eps_K(T, I_hat)) w_out - E(T, dT/dt) - D_F
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "calib/plan.h"
#include "calib/spec.h"
#include "calib/triad.h"

namespace gyrocal {

struct CompensateOptions {
  // dT/dt is the least-squares slope of temp_C over a centred window of this
  // full width (seconds), within one station when the data has a station
  // column. A window, not a two-point difference, because a real temperature
  // sensor is quantized and noisy.
  double dTdt_window_s = 60.0;
  // When not empty, a station id in the data must be one of these (the
  // plan's), or the row is rejected with its line.
  std::vector<std::string> known_stations;
  // Pulse size for `pulses` data.
  std::optional<double> S0_arcsec_per_pulse;
  // Data without a station column: the plan's timeline from the first row
  // (as fit reads it) names each row's station; rows past the plan's last
  // station are "(after the plan)".
  struct TimelineStation {
    std::string id;
    int64_t first_sample = 0, num_samples = 0;
  };
  std::vector<TimelineStation> timeline;
  double sample_rate_hz = 0;
  // The specific force (case axes, g) at a row, from its station and the
  // time since that station's first row: what a g-sensitive spec needs.
  std::function<Eigen::Vector3d(const std::string& station, double t_in_station_s)> specific_force_g;
  // The data's temp_C is the chamber's (the plan's temperature.source): with
  // a spec's thermal_lag_s, the gyro's temperature is its lag
  // (calib/thermal_lag.h, over the rows in file order), and dT/dt that
  // temperature's own rate.
  bool temp_is_chamber = false;
  bool IsValid(std::string* why) const;
};

struct CompensateSummary {
  struct Station {
    std::string id;  // empty when the data has no station column
    int64_t rows = 0;
    double sum_raw_deg_h = 0, sum_compensated_deg_h = 0;
  };
  int64_t rows = 0;
  bool had_temperature = false;
  std::vector<Station> stations;  // in the order met
  // What a reader of the output must know (no temp_C: compensated at
  // T_ref; a triad's bias_Tdot not applied).
  std::vector<std::string> notes;
};

// Reads data_path, writes out_path atomically (the input's header with the
// output column replaced by the compensated rate in the same unit). Memory
// stays bounded by the dT/dt window. Throws Error.
CompensateSummary CompensateCsv(const Spec& spec, const std::string& data_path, const std::string& out_path,
                                const CompensateOptions& options, const std::string& provenance_comment);

// A triad's data (rate_x_<unit>, rate_y_<unit>, rate_z_<unit>): each
// gyro's output inverted to its input a_i . w_U (calib/model.h's inverse,
// with its own temperature terms and g-terms), then the three inputs solved
// for the rate in unit axes, w_U = A^-1 (a_i . w_U), A's rows the input
// axes. The specific force comes from acc_x_g .. acc_z_g (or acc_x_m_s2 ..)
// columns where the data have them, else from options.specific_force_g by
// station. The rate columns are replaced by w_U in the same unit. dT/dt is
// taken as 0 (a rate-of-temperature term is then left uncompensated, and
// said so); rate units only (not increments or pulses).
CompensateSummary CompensateTriadCsv(const TriadSpec& spec, const std::string& data_path, const std::string& out_path,
                                     const CompensateOptions& options, const std::string& provenance_comment);

// What a plan tells compensation: its stations' ids and timeline, the
// sample rate, the temperature's source, the specific force by station, and
// the pulse size where options has none.
void SetPlanOptions(const Plan& plan, CompensateOptions* options);

// The plan at plan_path (none when empty) for compensating with a spec of
// any sensor: a triad's plan for a triad's spec, one gyro's for one gyro's;
// an IMU's compensation takes none (its accelerometers give the specific
// force). Throws Error naming the plan otherwise.
struct Calibration;
std::optional<Plan> ReadCompensationPlan(const Calibration& calibration, const std::string& plan_path,
                                         double max_samples);

// A spec of any sensor applied to a data file: CompensateCsv,
// CompensateTriadCsv, or an IMU's (io/imu_io.h CompensateImuCsv), with the
// plan's options (SetPlanOptions) where plan is not null. Throws Error.
CompensateSummary CompensateCalibrationCsv(const Calibration& calibration, const std::string& data_path,
                                           const std::string& out_path, const Plan* plan, CompensateOptions options,
                                           const std::string& provenance_comment);

}  // namespace gyrocal
