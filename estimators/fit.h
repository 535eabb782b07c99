// fit.h: the calibration fit (Ceres), its honest covariance, what a plan
// determines, and the IEEE 952 scale-factor figures.
//
// Problem set-up reads as verbs: build the whitened residuals of the bins,
// decide which parameters the data determines, solve, then report value,
// 1-sigma and covariance of those; the others are held at their nominal value
// and named as undetermined.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calib/noise.h"
#include "calib/observations.h"
#include "calib/params.h"
#include "calib/plan.h"
#include "calib/spec.h"

#include "estimators/thermal_hysteresis.h"

namespace gyrocal {

inline constexpr int kNumParams = static_cast<int>(kParams.size());

struct FitOptions {
  enum class Loss { kNone, kHuber, kCauchy };
  Loss loss = Loss::kNone;     // robust loss on the whitened residuals
  double loss_scale = 3.0;     // where the robust loss starts, in sigmas
  int max_iterations = 200;    // Levenberg-Marquardt iterations
  // Inflate the sigmas by sqrt(chi2/dof) when chi2/dof exceeds 1 by more
  // than three of its own standard deviations (the noise model is then too
  // optimistic for this data).
  bool inflate_on_bad_chi2 = true;
  // Per parameter: chosen by the data, always estimated, or held (the plan's
  // fit keys merged with --fix and --free).
  TermSettings terms = DefaultTermSettings();
  // Optional terms the data do not show are dropped (term_selection.h);
  // false estimates every term the plan determines.
  bool select_terms = true;
  // The noise model of the bins, when it is not the nominal spec's: the
  // terms of the plan's Allan station, and where they come from.
  std::optional<NoiseTerms> noise_model;
  std::string noise_model_source;
  bool IsValid(std::string* why) const;
};

// Which parameters the residuals determine: admitted one at a time, best
// determined first (smallest sigma / plausible range), a parameter is kept
// when its column of the whitened Jacobian is not (numerically) a
// combination of the kept ones and when, with it, every kept parameter's
// 1-sigma stays inside its plausible range. Returns the kept kParams indices
// (ascending) and their covariance (file units).
struct Identification {
  std::vector<int> determined;
  Eigen::MatrixXd covariance;  // over `determined`, file units
  std::array<bool, kParams.size()> is_determined{};
};
// Only parameters with allowed[k] are candidates (a held term is not). The
// plausible ranges are the gyro's grade's (calib/params.h PlausibleAbs).
Identification Identify(const Eigen::MatrixXd& J_whitened_model_units,
                        const std::array<bool, kParams.size()>& allowed, Grade grade = Grade::kTactical);

struct StationResidual {
  std::string id;
  int bins = 0;
  double table_rate_deg_s = 0;      // the plan's
  double temp_C = 0;                // mean over its bins
  double reference_rate_deg_h = 0;  // mean case rate about the nominal IRA axis
  double model_bias_deg_h = 0;      // E + D_F of the fitted model at its temperature
  bool rate_table = false;          // IRA along the table axis, non-zero rate
  // The temperatures its bins covered (none when they did not move) and
  // its mean temperature rate (StationFitRow's).
  std::optional<std::array<double, 2>> temp_span_C;
  double temp_rate_C_per_min = 0;
  std::vector<StationFitRow::TempSegment> temp_segments;
  double residual_deg_h = 0;  // measured - model, sample-weighted over its bins
  double normalized = 0;      // residual / its 1-sigma
  bool downweighted = false;  // by the robust loss
};

struct Ieee952Figures {
  bool available = false;
  std::string why_not;
  int stations = 0;
  int mounts_left_out = 0;  // rate stations at other mounts than the one taken (IEEE 952's test is at one)
  double scale_factor = 0, scale_factor_sigma = 0;  // output per input, least-squares line
  double bias_deg_h = 0;                            // its intercept
  double nonlinearity_ppm = 0;                      // largest |deviation| / |output|
  // The largest station-mean 1-sigma relative to that station's output:
  // what a nonlinearity figure of pure noise is made of.
  double nonlinearity_floor_ppm = 0;
  // The same with a line per sign of the rate (asymmetry taken out).
  bool separate_lines_available = false;
  double nonlinearity_separate_ppm = 0;
  bool asymmetry_available = false;
  double asymmetry_ppm = 0, asymmetry_sigma_ppm = 0;  // (K+ - K-) / mean(K+, K-)
};

// The significance test of one optional term (file units): its value and
// 1-sigma in the last fit that included it, and z = value / sigma, the test
// against zero (a nominal is where the fit starts, never the null).
struct TermTest {
  bool tested = false;
  bool dropped = false;  // not shown by the data: held at 0
  double value = 0, sigma = 0, z = 0;
};

// The gyro's thermal lag behind the chamber, fitted with the model's
// parameters (estimators/thermal_lag_fit.h): its value, 1-sigma (none:
// undetermined) and covariance with the determined parameters (file units,
// the order of Identification::determined).
struct ThermalLagEstimate {
  double value_s = 0;
  std::optional<double> sigma_s;
  Eigen::VectorXd covariance_with_params;
  double chi2_without_lag = 0;  // the same model at no lag
  // Measured from the data's temp_C and temp_chamber_C (estimators/
  // sensor_lag.h), not fitted with the parameters: no covariance with them.
  bool from_columns = false;
  // From the columns, a lag that does not show against none: its bounds at
  // k = 1 and k = 2 (sensor_lag.h), none when the columns are the same
  // readings (same_readings) or the chamber's does not move.
  std::optional<std::array<double, 2>> upper_bound_s;
  bool same_readings = false;
};

struct FitResult {
  bool converged = false;
  std::string solver_report;  // Ceres' brief report
  ModelBlocks blocks;         // solution, model units (undetermined ones at nominal)
  Identification id;
  std::array<std::optional<double>, kParams.size()> sigma;  // file units; none = undetermined
  double chi2 = 0;
  int dof = 0;
  double sigma_scale = 1.0;  // inflation applied to every sigma
  int residuals = 0;
  std::vector<StationResidual> stations;
  Ieee952Figures ieee952;
  HysteresisFigure hysteresis;  // heating against cooling, with ramps in the plan
  std::array<TermTest, kParams.size()> tests{};
  std::array<bool, kParams.size()> fixed{};  // held by the user's choice
  std::array<bool, kParams.size()> off{};    // not in the model (TermMode::kOff)
  std::string noise_model;                    // what weighed the residuals
  std::optional<ThermalLagEstimate> thermal_lag;  // a chamber's log: the lag fitted with the rest
};

// Fits the bins of one run. nominal (optional) gives start values, the values
// of undetermined parameters (never of determined ones, nor of a term the
// data do not show, which is held at 0), and the noise model; without it the start is
// the ideal gyro (all zero) and the noise comes from the data's scatter.
// Throws Error for input problems; returns converged = false when the solver
// fails.
FitResult FitBins(const Plan& plan, const std::vector<Bin>& bins, const Spec* nominal, double T_ref_C,
                  double full_scale_deg_h, const FitOptions& options);

// The raw residuals (measured - model, deg/h) of the bins at the fit's
// solution and their Jacobian over its estimated parameters (file units,
// columns in the order of fit.id.determined).
void RawResidualsAndJacobian(const std::vector<Bin>& bins, const FitResult& fit, double T_ref_C,
                             double full_scale_deg_h, Eigen::VectorXd* r, Eigen::MatrixXd* J);

// I_fs of the nonlinearity polynomial, deg/s: the spec's full_scale_deg_s
// when it has one, else the plan's largest table rate (1 deg/s for a plan
// without rates, where the nonlinearity is undetermined anyway).
double FullScaleFor_deg_s(const Plan& plan, const Spec* spec);

// Predicted 1-sigma of every parameter from the plan alone (inverse Fisher
// information of the same whitened residuals, at the spec's values, noise
// from the spec); none = undetermined.
// `sigma` is for the model a fit uses when the gyro shows no optional term:
// the core terms, the free ones, and the optional terms non-zero in the spec;
// `sigma_all_terms` for every term the plan determines. Held terms are in
// neither.
// One equipment term's share of every parameter (estimators/equipment_budget.h).
struct BudgetTerm {
  std::string name;  // the plan's equipment key, e.g. "table_rate_ppm"
  double u = 0;      // its standard uncertainty, in the key's unit
  std::array<double, kParams.size()> shift{};  // file units, per parameter
};

struct PlanCheck {
  std::array<std::optional<double>, kParams.size()> sigma, sigma_all_terms;
  // With the plan's equipment: each term's share of `sigma`'s parameters, and
  // the combined sigma (root sum of squares); empty without equipment.
  std::vector<BudgetTerm> equipment;
  std::array<std::optional<double>, kParams.size()> sigma_combined;
  // The noise terms the plan's longest allan station would give, from one
  // simulated run of it analysed as the fit analyses it (file units); none
  // without an allan station.
  std::optional<std::array<Estimate, kNoiseSize>> noise;
  std::string noise_station;
  std::array<bool, kParams.size()> fixed{}, off{};
  int bins = 0;
  // What the plan's Allan stations can show of the spec's noise terms: for
  // each of B, K and R the spec gives, the tau from which it stands over the
  // terms below it, against the longest tau the longest allan station
  // reaches (half its duration). One line each.
  std::vector<std::string> noise_reach;
  // A chamber-source plan with the spec's thermal_lag_s: the lag's
  // predicted 1-sigma (s), fitted with the model's terms (`sigma` is then
  // joint with it); none otherwise or when the plan cannot determine it.
  std::optional<double> thermal_lag_sigma_s;
};
// PlanCheck's noise terms (and their station) alone: one simulated run of
// the plan's longest allan station, none without one.
std::optional<std::array<Estimate, kNoiseSize>> PredictedNoise(const Plan& plan, const Spec& spec,
                                                               std::string* station);
// A nominal without noise gives no bin a sigma (a fitted spec whose plan
// had no allan station leaves every noise term undetermined): Error naming
// the spec (and the gyro, axis >= 0), before plan check or plan design.
void RequireNoise(const Spec& nominal, const std::string& spec_path, int axis);
// terms: the fit's term settings; none = the plan's fit keys.
PlanCheck CheckPlan(const Plan& plan, const Spec& spec, const ObservationOptions& options,
                    const TermSettings* terms = nullptr);

// The IEEE 952 figures from the rate-table stations: IRA along the table
// axis, non-zero table rate, at T_ref, no ramp.
struct BinCovariance;
Ieee952Figures Ieee952FromBins(const Plan& plan, const std::vector<Bin>& bins, const BinCovariance& bin_cov,
                               double T_ref_C);

}  // namespace gyrocal
