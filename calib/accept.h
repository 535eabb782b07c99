// accept.h: acceptance testing of a spec against a procurement limits file
// (DESIGN §4 "Limits").
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "calib/spec.h"

namespace gyrocal {

inline constexpr int kLimitsMajorVersion = 1;

struct Limit {
  std::string key;     // a parameter or noise key, or a figure key (below)
  std::string text;    // as written: "max_abs: 10", "range: [1, 5]"
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  int line = 0;
  // A thermal limit's temperatures (IsThermalLimitKey): [T0, T1] degC, T0 < T1.
  std::optional<std::array<double, 2>> T_range_C;
};

// How a value with its uncertainty meets a limit (the limits file's
// `decision.rule`), with the interval I = value +/- k sigma:
//  - kThreeWay (`iso14253`, the default; ISO 14253-1): PASS when I lies
//    inside the limit, FAIL when it lies wholly outside, else INCONCLUSIVE.
//  - kGuardedAcceptance (`guarded_acceptance`, for a supplier proving
//    conformance): PASS only when I lies inside, else FAIL.
//  - kSimple (`simple`): the value against the limit, no guard band.
enum class DecisionRule { kThreeWay, kGuardedAcceptance, kSimple };
const char* DecisionRuleName(DecisionRule r);

// What a spec's warnings do to the verdict (the limits file's
// `decision.on_warning`): kInconclusive (`inconclusive`, the default) makes
// a PASS INCONCLUSIVE, with the warnings as its reason; kReport (`report`)
// lets the verdict stand. Either way the warnings are listed.
enum class OnWarning { kInconclusive, kReport };
const char* OnWarningName(OnWarning w);

struct Limits {
  std::string path;
  std::vector<Limit> limits;
  double coverage_k = 2.0;  // guard band: the interval is value +/- k sigma
  DecisionRule rule = DecisionRule::kThreeWay;
  OnWarning on_warning = OnWarning::kInconclusive;
  bool require_sigma = false;  // a value without an uncertainty is INCONCLUSIVE
};

// The keys of figures a spec derives from its fit, which a limit may name
// besides the parameters and noise terms: the IEEE 952 figures
// (scale_factor_error_ppm, nonlinearity_ppm, nonlinearity_separate_ppm,
// asymmetry_ppm) and turn-on to turn-on repeatability (bias_repeatability_deg_h,
// eps_K_repeatability_ppm). With their units.
const char* FigureKeyUnit(const std::string& key);  // nullptr: not a figure key

// The thermal limits, each on a fitted curve over a temperature range (the
// limit's T_range_C): bias_over_temperature_deg_h (D_F + D_T1 dT + D_T2 dT^2)
// and scale_factor_error_over_temperature_ppm (eps_K0 + eps_K_T1 dT), the
// curves of calib/thermal.h. Each is judged at the curve's worst point over
// the range: the temperature where the interval value +/- k sigma (k = 0
// under `simple` or without a sigma) comes nearest a bound or passes it
// furthest, from a grid of 401 temperatures refined by golden section, and
// the point with the worst verdict of the grid when that is worse. The row
// names the temperature. A term the tests did not determine makes the row
// INCONCLUSIVE naming it (FAIL under guarded acceptance). A range reaching
// beyond the temperatures the fit saw (FitTemperatureSpan_C, by more than
// kExtrapolationTolerance_C) is extrapolation: the row says so, and a PASS
// becomes INCONCLUSIVE (FAIL under guarded acceptance); likewise a spec that
// does not give the span.
bool IsThermalLimitKey(const std::string& key);
inline constexpr double kExtrapolationTolerance_C = 0.5;

enum class Verdict { kPass, kFail, kInconclusive };
const char* VerdictName(Verdict v);
int ExitCodeOf(Verdict v);  // 0 PASS, 1 FAIL, 3 INCONCLUSIVE

struct LimitResult {
  Limit limit;
  bool determined = true;       // false: the tests did not determine the quantity
  double value = 0;
  std::optional<double> sigma;  // none: judged on the value alone
  std::optional<double> upper_bound;  // an undetermined quantity's, where the spec gives one
  double margin = 0;            // distance to the nearest bound, inside > 0 (units of the key)
  std::optional<double> margin_sigmas;
  // The probability that the true value lies outside the limit, for a
  // normal distribution of mean value and standard deviation sigma (none
  // without a sigma).
  std::optional<double> probability_outside;
  Verdict verdict = Verdict::kPass;
  std::string basis;            // how it was judged, when not on value +/- k sigma
  std::optional<double> worst_temp_C;  // a thermal limit's: where the curve was judged
};

struct Acceptance {
  std::vector<LimitResult> results;
  Verdict overall = Verdict::kPass;
  // The spec's warnings (SpecWarnings, TriadWarnings), and, when they turned
  // a PASS into INCONCLUSIVE, the reason saying so (else empty).
  std::vector<std::string> warnings;
  std::string overall_reason;
  // A PASS's caveat: rows passed on values without a sigma (else empty).
  std::string overall_note;
};

// Judges every limit by the limits' rule (DecisionRule). A quantity the
// tests did not determine gets a row too: PASS when its upper bound (whose
// confidence the row states) lies inside the limit and is at the stated
// coverage, else INCONCLUSIVE (FAIL under guarded acceptance). A spec's
// noise bound is at 68% (k = 1): for a larger coverage_k it cannot show a
// PASS (the spec holds no bound at that coverage), except under `simple`.
// One held at the nominal's value (`held_from: nominal`) was not measured,
// and is INCONCLUSIVE (FAIL under guarded acceptance) whatever that value.
// A value without a sigma is judged on the value (INCONCLUSIVE with
// require_sigma). A nonlinearity figure (a maximum) takes
// its noise floor as its uncertainty, and one within its noise (under three
// floors) never FAILs: at worst INCONCLUSIVE. A repeatability (a standard
// deviation over n runs) takes sd / sqrt(2 (n - 1)).
// Then the spec's warnings under limits.on_warning (OnWarning).
Acceptance Judge(const Spec& spec, const Limits& limits);

// A triad's limits. A key names one gyro, "x.eps_K_ppm" (in the triad's
// names: x.ia_Y_mrad, z.g_X_deg_h_per_g), or each gyro that has it,
// "all.bias_deg_h" (a row per gyro; all.ia_X_mrad judges y and z only).
// Two keys judge the triad: inter_axis_angle_deg (a row per pair of axes,
// on the angle itself: a range such as [89.9, 90.1]) and
// g_sensitivity_deg_s_per_g (the largest linear g-term of the three gyros,
// in deg/s/g: every term judged, the row the worst verdict's; a term not
// shown by the data counts with the value and sigma of the fit that
// included it).
struct TriadSpec;
Acceptance JudgeTriad(const TriadSpec& spec, const Limits& limits);
// A spec of any sensor (calib/calibration.h): Judge for one gyro's,
// JudgeTriad for a triad's or an IMU's gyros.
struct Calibration;
Acceptance Judge(const Calibration& calibration, const Limits& limits);
// True when `key` is one a triad's limits may hold.
bool IsTriadLimitKey(const std::string& key);
// The values the quantity a limit key names may take (calib/params.h), or
// none for a key no limit may name. Its min is 0 for a quantity that is
// never negative (noise terms, maxima, deviations).
std::optional<NumberRange> LimitKeyRange(const std::string& key);

}  // namespace gyrocal
