// params.h: the model parameters and noise terms by name, declared once.
//
// Each entry ties a spec key (file units) to its place in the model's
// parameter blocks (model units, see model.h), its unit and the range a
// physically plausible value lies in (used to call a parameter undetermined
// when its 1-sigma would exceed it).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calib/model.h"

namespace gyrocal {

enum class Block { kScaleFactor, kBias, kMisalignment };

struct ParamInfo {
  const char* key;          // spec key, file units
  Block block;              // parameter block in the model
  int index;                // index in that block
  double file_to_model;     // model value = file value * file_to_model
  const char* unit;         // file unit, for tables
  double plausible_abs;     // |value| a real gyro stays below, file units
};

// In the order of DESIGN §4, which is also the order in which a fit admits
// parameters when it decides what a plan determines (the leading terms first).
inline constexpr std::array<ParamInfo, 20> kParams = {{
    {"eps_K_ppm", Block::kScaleFactor, kEpsK0_ppm, 1.0, "ppm", 1e4},
    {"bias_deg_h", Block::kBias, kBias_deg_h, 1.0, "deg/h", 100.0},
    {"theta_x_mrad", Block::kMisalignment, kThetaX_rad, 1e-3, "mrad", 10.0},
    {"theta_y_mrad", Block::kMisalignment, kThetaY_rad, 1e-3, "mrad", 10.0},
    {"eps_K_T1_ppm_per_C", Block::kScaleFactor, kEpsKT1_ppm_per_C, 1.0, "ppm/degC", 100.0},
    {"eps_K_asym_ppm", Block::kScaleFactor, kEpsKAsym_ppm, 1.0, "ppm", 1e3},
    {"eps_K_nl2_ppm", Block::kScaleFactor, kEpsKNl2_ppm, 1.0, "ppm", 1e3},
    {"eps_K_nl3_ppm", Block::kScaleFactor, kEpsKNl3_ppm, 1.0, "ppm", 1e3},
    {"bias_T1_deg_h_per_C", Block::kBias, kBiasT1_deg_h_per_C, 1.0, "deg/h/degC", 1.0},
    {"bias_T2_deg_h_per_C2", Block::kBias, kBiasT2_deg_h_per_C2, 1.0, "deg/h/degC^2", 0.1},
    {"bias_Tdot_deg_h_per_C_min", Block::kBias, kBiasTdot_deg_h_per_C_min, 1.0, "deg/h/(degC/min)", 10.0},
    {"g_IRA_deg_h_per_g", Block::kBias, kG_IRA_deg_h_per_g, 1.0, "deg/h/g", 100.0},
    {"g_IRX_deg_h_per_g", Block::kBias, kG_IRX_deg_h_per_g, 1.0, "deg/h/g", 100.0},
    {"g_IRY_deg_h_per_g", Block::kBias, kG_IRY_deg_h_per_g, 1.0, "deg/h/g", 100.0},
    {"gg_IRA_IRA_deg_h_per_g2", Block::kBias, kGG_AA_deg_h_per_g2, 1.0, "deg/h/g^2", 10.0},
    {"gg_IRX_IRX_deg_h_per_g2", Block::kBias, kGG_XX_deg_h_per_g2, 1.0, "deg/h/g^2", 10.0},
    {"gg_IRY_IRY_deg_h_per_g2", Block::kBias, kGG_YY_deg_h_per_g2, 1.0, "deg/h/g^2", 10.0},
    {"gg_IRX_IRY_deg_h_per_g2", Block::kBias, kGG_XY_deg_h_per_g2, 1.0, "deg/h/g^2", 10.0},
    {"gg_IRX_IRA_deg_h_per_g2", Block::kBias, kGG_XA_deg_h_per_g2, 1.0, "deg/h/g^2", 10.0},
    {"gg_IRY_IRA_deg_h_per_g2", Block::kBias, kGG_YA_deg_h_per_g2, 1.0, "deg/h/g^2", 10.0},
}};
// The gyro's thermal lag behind the chamber (calib/thermal_lag.h), a spec
// parameter outside the model's blocks: it moves the temperature the model
// is evaluated at, not the output. Written under `parameters` when a spec
// has it; 0 or absent is no lag.
struct ThermalLagInfo {
  const char* key = "thermal_lag_s";
  const char* unit = "s";
  double load_max = 1e6;  // s: 10 days, past any gyro's housing
};
inline constexpr ThermalLagInfo kThermalLag{};

// The first g-sensitivity entry of kParams: the g and gg terms follow it.
inline constexpr int kFirstGParam = 11;

// A gyro's grade (the plan's `grade`): how far from ideal a real gyro of
// its class may be. A fitted value beyond its grade's range is refused as a
// likely unit or sign mistake. kParams.plausible_abs is the tactical range
// (navigation grade keeps it: the check looks for mistakes, not for a poor
// gyro); an industrial range is 10 times it for the bias and temperature
// terms, 3 times for the scale-factor terms and 2 times for the
// misalignment; a consumer (MEMS) range 100, 10 and 5 times (a bias of
// 10^4 deg/h, an eps_K of 10%).
enum class Grade { kNavigation, kTactical, kIndustrial, kConsumer };
const char* GradeName(Grade g);
bool ParseGrade(const std::string& text, Grade* g);
double PlausibleAbs(int param, Grade g);

// The core terms, always estimated where a plan determines them: the first
// four of kParams. The others are optional: a fit estimates them only when
// the data show them (estimators/term_selection.h).
inline constexpr int kNumCoreParams = 4;
inline constexpr bool IsCoreParam(int k) { return k < kNumCoreParams; }

// How a fit treats one parameter: chosen by the data (optional terms),
// always estimated, held at a given value, or left out of the model (a
// g-sensitivity term the plan's g_sensitivity does not ask for: held at 0,
// not tested, not written).
enum class TermMode { kAuto, kFree, kFixed, kOff };
struct TermSetting {
  TermMode mode = TermMode::kAuto;
  std::optional<double> value;  // kFixed: file units; none = the nominal value (0 without one)
};
using TermSettings = std::array<TermSetting, kParams.size()>;
// Applies "NAME" or "NAME=VALUE" (fix) or "NAME" (free) to settings; throws
// Error naming `where` for an unknown name, a bad value, or a term both fixed
// and freed.
void ApplyFixSetting(const std::string& text, const std::string& where, TermSettings* settings);
void ApplyFreeSetting(const std::string& name, const std::string& where, TermSettings* settings);
// A term named twice among the fix and free settings (--fix A=1 --fix A=2,
// --fix A --free A, or the same in a plan's fit.fix and fit.free): one would
// silently win over the other. Each setting is its text (NAME or
// NAME=VALUE) and where it was given; throws Error at the second naming.
struct GivenSetting {
  std::string text, where;
};
void RefuseRepeatedTerms(const std::vector<GivenSetting>& settings);

// The Allan-variance noise terms (DESIGN §3), file units.
enum NoiseIndex {
  kQ_arcsec = 0,
  kN_deg_rt_h,
  kB_deg_h,
  kK_deg_h_rt_h,
  kR_deg_h2,
  kMarkovSigma_deg_h,
  kMarkovTau_s,
  kNoiseSize
};
struct NoiseInfo {
  const char* key;
  const char* unit;
  // The largest value a file may give (file units; never negative): 10 times
  // or more beyond a consumer MEMS gyro's, so only a unit slip exceeds it.
  double load_max;
};
inline constexpr std::array<NoiseInfo, kNoiseSize> kNoise = {{
    {"Q_arcsec", "arcsec", 1e4},
    {"N_deg_rt_h", "deg/sqrt(h)", 1e3},
    {"B_deg_h", "deg/h", 1e5},
    {"K_deg_h_rt_h", "deg/h/sqrt(h)", 1e5},
    {"R_deg_h2", "deg/h^2", 1e7},
    {"markov_sigma_deg_h", "deg/h", 1e5},
    {"markov_tau_s", "s", 1e8},
}};

// The range a number read from a plan, spec, limits or nominal file may
// take. A value beyond it is a unit or sign slip (deg/s for deg/h, ms for s,
// K for degC) or garbage, never a real instrument: each bound lies a factor
// of 10 or more beyond anything real. Readers refuse it at load, naming the
// range (io/yaml_util.h ReadNumberIn).
struct NumberRange {
  const char* key;     // the quantity, as messages name it
  double min, max;
  bool min_open;       // min itself is outside (a positive quantity)
  const char* unit;
};
inline constexpr std::array<NumberRange, 30> kInputRanges = {{
    {"latitude_deg", -90, 90, false, "deg"},
    {"height_m", -1e4, 1e5, false, "m"},
    {"sample_rate_hz", 0, 1e6, true, "Hz"},
    {"temperature_C", -273.15, 500, false, "degC"},
    {"temp_ramp_C_per_min", -200, 200, false, "degC/min"},
    {"duration_s", 0, 1e15, true, "s"},  // long ones are refused by the samples they cost (CheckPlanSize)
    {"settle_s", 0, 1e6, false, "s"},
    {"table_rate_deg_s", -1e5, 1e5, false, "deg/s"},
    {"angle_deg", -1e5, 1e5, false, "deg"},
    // A rate table's top is at most a few metres across: 100 is mm written as m.
    {"offset_m", -5, 5, false, "m"},
    {"S0_arcsec_per_pulse", 0, 1e4, true, "arcsec"},
    {"table_rate_ppm", 0, 1e5, false, "ppm"},
    {"table_rate_offset_deg_s", 0, 100, false, "deg/s"},
    {"tilt_mrad", 0, 100, false, "mrad"},
    {"temperature_uncertainty_C", 0, 100, false, "degC"},
    {"full_scale_deg_s", 0.01, 1e5, false, "deg/s"},  // below 36 deg/h no gyro is built
    {"tau_s", 0, 1e9, false, "s"},
    {"coverage_k", 0, 10, true, ""},  // k = 0 would judge on the value alone
    {"inter_axis_angle_deg", 0, 180, false, "deg"},
    {"rotation_deg_s", 0, 1e5, true, "deg/s"},
    {"pose_s", 0, 1e6, true, "s"},
    {"acc_noise_m_s2", 0, 10, false, "m/s^2"},
    {"ppm", -1e6, 1e6, false, "ppm"},
    {"deg_h", -1e5, 1e5, false, "deg/h"},
    {"deg_s_per_g", -1e3, 1e3, false, "deg/s/g"},
    {"ppm_not_negative", 0, 1e6, false, "ppm"},
    {"deg_h_not_negative", 0, 1e5, false, "deg/h"},
    // An IMU's output per unit of input (counts, or volts), positive: a
    // negative one would flip an axis the sign checks rest on.
    {"rate_per_deg_s", 0, 1e12, true, "per deg/s"},
    {"acc_per_m_s2", 0, 1e12, true, "per m/s^2"},
    // An unsigned part's zero code: mid-scale of 12 to 32 bits.
    {"zero_counts", 0, 4294967296.0, false, "counts"},
}};
// The range of kInputRanges under key (a key it lacks is a programming
// error: std::logic_error).
const NumberRange& InputRange(const char* key);
// The range a parameter's value (or a noise term's) read from a file may
// take: 10 times the consumer grade's plausible range (a value a fit would
// refuse may still be a nominal, but not one of another unit), and
// [0, load_max] for a noise term. `key` names it in messages.
NumberRange ParamLoadRange(int param);
NumberRange NoiseLoadRange(int noise);
// Whether x lies in r.
inline bool InRange(double x, const NumberRange& r) {
  return (r.min_open ? x > r.min : x >= r.min) && x <= r.max;
}
// "[-90, 90] deg", "(0, 1e+06] Hz": the range as messages give it.
std::string RangeText(const NumberRange& r);

// Index into kParams by key, or -1.
int ParamIndex(const std::string& key);
int NoiseIndexOf(const std::string& key);
// The file unit of a parameter or noise key, or "".
const char* UnitOfKey(const std::string& key);

// A value with its 1-sigma (none = not estimated). An undetermined entry
// carries no estimate: the data could not determine it, and `value` is only
// where it was held (its nominal value, 0 without one), used when the spec
// drives a simulation or compensation.
struct Estimate {
  double value = 0.0;
  std::optional<double> sigma;
  bool undetermined = false;
  std::optional<std::array<double, 2>> tau_range_s;  // noise terms: the taus that support it
  // An undetermined term: how large the data allow it to be, where they
  // give a bound (the file's `upper_bound`); acceptance judges on it.
  std::optional<double> upper_bound;
  // The same at coverage factor k = 2 (the file's `upper_bound_k2`): what an
  // acceptance at coverage_k = 2 judges on. A noise term's upper_bound is at
  // k = 1 (68%, under every Allan point's 68% upper bound).
  std::optional<double> upper_bound_k2;
  // An undetermined term held at a value that came from elsewhere, not from
  // the data: "nominal" (the file's `held_from`); empty otherwise.
  std::string held_from;
  // Held at `value` by the user's choice (--fix, or the plan's fit.fix).
  bool fixed = false;
  // An optional term the data did not show against zero: held at `value`
  // (0 from a fit; older specs may give the nominal's); tested_value and
  // tested_sigma come from the fit that included it, bound_95 =
  // |tested_value| + 1.96 tested_sigma.
  bool not_significant = false;
  double tested_value = 0;
  double tested_sigma = 0;
  double bound_95 = 0;
  std::string note;
};

// A g-sensitivity term that is not in the model: never estimated, tested,
// held or given; a spec leaves it out.
inline bool TermAbsent(int k, const Estimate& e) {
  return k >= kFirstGParam && e.value == 0.0 && !e.sigma && !e.undetermined && !e.fixed && !e.not_significant &&
         !e.upper_bound;
}

// What the plan's g_sensitivity asks the model to have (IEEE 1431): no
// g-terms, the linear ones, or the linear and quadratic ones. A single
// gyro's default follows the grade: linear for industrial and consumer
// (MEMS) gyros, none for tactical and navigation ones; a triad's and an
// IMU's is linear for every grade (io/plan_io.cpp, calib/imu.h).
enum class GSensitivity { kNone, kLinear, kQuadratic };
const char* GSensitivityName(GSensitivity g);
bool ParseGSensitivity(const std::string& text, GSensitivity* g);
GSensitivity DefaultGSensitivity(Grade grade);
// Sets the g-terms the model leaves out to kOff, the others to kAuto.
void ApplyGSensitivity(GSensitivity g, TermSettings* settings);
// Every term chosen by the data, no g-terms: a plan's and a fit's default.
inline TermSettings DefaultTermSettings() {
  TermSettings s{};
  ApplyGSensitivity(GSensitivity::kNone, &s);
  return s;
}

// The model's parameter blocks (model units).
struct ModelBlocks {
  double sf[kSfSize] = {};
  double bias[kBiasSize] = {};
  double mis[kMisSize] = {};
  double* Block(gyrocal::Block b) {
    return b == Block::kScaleFactor ? sf : b == Block::kBias ? bias : mis;
  }
  const double* Block(gyrocal::Block b) const {
    return b == Block::kScaleFactor ? sf : b == Block::kBias ? bias : mis;
  }
};

// Parameter k (kParams index) of the blocks, in its file unit.
inline double FileValue(const ModelBlocks& b, int k) {
  return b.Block(kParams[k].block)[kParams[k].index] / kParams[k].file_to_model;
}

}  // namespace gyrocal
