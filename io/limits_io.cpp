#include "io/limits_io.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "calib/error.h"
#include "io/number.h"
#include "io/yaml_util.h"

namespace gyrocal {

namespace {

// A bound of a limit on a quantity of range q: no larger in magnitude than
// the quantity can be (a bound beyond is a unit slip, not a looser limit).
double ReadBound(const YAML::Node& node, const std::string& what, const NumberRange& q, const std::string& path) {
  const double a = std::max(std::abs(q.min), std::abs(q.max));
  return ReadNumberIn(node, what, NumberRange{q.key, -a, a, false, q.unit}, path);
}

// The bounds of one limit: max_abs, or range, or min and/or max.
void ReadBounds(const YAML::Node& b, const std::string& what, const NumberRange& q, const std::string& path,
                Limit* lim) {
  const bool abs = bool(b["max_abs"]), range = bool(b["range"]), lo = bool(b["min"]), hi = bool(b["max"]);
  if ((abs && (range || lo || hi)) || (range && (lo || hi)) || !(abs || range || lo || hi))
    throw Error(path, lim->line, what + ": give max_abs, or range, or min and/or max");
  if (abs) {
    const double a = ReadBound(b["max_abs"], what + " max_abs", q, path);
    lim->lo = -a;
    lim->hi = a;
    lim->text = "|x| <= " + FormatDouble(a);
  } else if (range) {
    const YAML::Node r = b["range"];
    if (!r.IsSequence() || r.size() != 2) throw Error(path, LineOf(r), what + ": range must be [lo, hi]");
    lim->lo = ReadBound(r[0], what + " range", q, path);
    lim->hi = ReadBound(r[1], what + " range", q, path);
    lim->text = FormatDouble(lim->lo) + " <= x <= " + FormatDouble(lim->hi);
  } else {
    if (lo) lim->lo = ReadBound(b["min"], what + " min", q, path);
    if (hi) lim->hi = ReadBound(b["max"], what + " max", q, path);
    lim->text = lo && hi ? FormatDouble(lim->lo) + " <= x <= " + FormatDouble(lim->hi)
                : lo     ? "x >= " + FormatDouble(lim->lo)
                         : "x <= " + FormatDouble(lim->hi);
  }
}

// One rule for every way a limit is written: the values it admits, within
// those the quantity can take, must be more than a point (max_abs: 0,
// min above max, max: 0 on a noise term are limits no gyro can pass).
void CheckCanPass(const Limit& lim, const std::string& what, const NumberRange& q, const std::string& path) {
  const double lo = std::max(lim.lo, q.min), hi = std::min(lim.hi, q.max);
  if (lo < hi) return;
  const std::string why = lim.lo >= lim.hi ? "the interval is empty"
                                           : "'" + lim.key + "' lies in " + RangeText(q) + ", so no value can pass";
  throw Error(path, lim.line, what + " (" + lim.text + "): " + why);
}

// decision.on_warning: inconclusive (the default) or report.
OnWarning ReadOnWarning(const YAML::Node& n, const std::string& path) {
  const std::string v = ReadString(n, "'decision.on_warning'", path);
  if (v == "inconclusive") return OnWarning::kInconclusive;
  if (v == "report") return OnWarning::kReport;
  throw Error(path, LineOf(n), "'decision.on_warning' is " + QuotedField(v) + ", not inconclusive or report");
}

void ReadDecision(const YAML::Node& d, const std::string& path, Limits* out) {
  RequireMap(d, "'decision'", path);
  CheckKeys(d, {"coverage_k", "rule", "on_warning"}, "'decision'", path);
  if (d["on_warning"]) out->on_warning = ReadOnWarning(d["on_warning"], path);
  if (d["rule"]) {
    const std::string rule = ReadString(d["rule"], "'decision.rule'", path);
    if (rule == "iso14253") out->rule = DecisionRule::kThreeWay;
    else if (rule == "guarded_acceptance") out->rule = DecisionRule::kGuardedAcceptance;
    else if (rule == "simple") out->rule = DecisionRule::kSimple;
    else
      throw Error(path, LineOf(d["rule"]),
                  "'decision.rule' is " + QuotedField(rule) + ", not iso14253, guarded_acceptance or simple");
  }
  if (d["coverage_k"])
    out->coverage_k = ReadNumberIn(d["coverage_k"], "'decision.coverage_k'", InputRange("coverage_k"), path);
}

// A thermal limit's T_range_C: [T0, T1] degC, finite, T0 < T1.
std::array<double, 2> ReadTemperatureRange(const YAML::Node& r, const std::string& what, const std::string& path) {
  if (!r.IsSequence() || r.size() != 2) throw Error(path, LineOf(r), what + ": T_range_C must be [T0, T1] in degC");
  const NumberRange& q = InputRange("temperature_C");
  const std::array<double, 2> T = {ReadNumberIn(r[0], what + " T_range_C", q, path),
                                   ReadNumberIn(r[1], what + " T_range_C", q, path)};
  if (!(T[0] < T[1]))
    throw Error(path, LineOf(r),
                what + ": T_range_C [" + FormatDouble(T[0]) + ", " + FormatDouble(T[1]) + "] must have T0 < T1");
  return T;
}

Limit ReadLimit(const YAML::Node& key, const YAML::Node& b, const std::string& path) {
  Limit lim;
  lim.key = key.Scalar();
  lim.line = LineOf(key);
  const std::optional<NumberRange> q = LimitKeyRange(lim.key);
  if (!q)
    throw Error(path, lim.line,
                "unknown key " + QuotedField(lim.key) +
                    ": not a parameter, noise term or figure of a spec (figures: scale_factor_error_ppm, "
                    "nonlinearity_ppm, nonlinearity_separate_ppm, asymmetry_ppm, bias_repeatability_deg_h, "
                    "eps_K_repeatability_ppm, bias_over_temperature_deg_h, "
                    "scale_factor_error_over_temperature_ppm; a triad's: x.KEY, all.KEY, inter_axis_angle_deg, "
                    "g_sensitivity_deg_s_per_g)");
  const std::string what = "limit on '" + lim.key + "'";
  RequireMap(b, what, path);
  const std::string rest = lim.key.substr(lim.key.find('.') + 1);  // a triad's x.KEY, all.KEY
  if (!IsThermalLimitKey(rest)) {
    CheckKeys(b, {"max_abs", "max", "min", "range"}, what, path);
  } else {
    CheckKeys(b, {"max_abs", "max", "min", "range", "T_range_C"}, what, path);
    if (!b["T_range_C"]) throw Error(path, lim.line, what + ": give T_range_C: [T0, T1], the temperatures in degC");
    lim.T_range_C = ReadTemperatureRange(b["T_range_C"], what, path);
  }
  ReadBounds(b, what, *q, path, &lim);
  if (lim.T_range_C)
    lim.text += " over [" + FormatDouble((*lim.T_range_C)[0]) + ", " + FormatDouble((*lim.T_range_C)[1]) + "] degC";
  CheckCanPass(lim, what, *q, path);
  return lim;
}

}  // namespace

Limits ReadLimits(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  CheckVersion(root, "gyrocal_limits", kLimitsMajorVersion, path);
  CheckKeys(root, {"gyrocal_limits", "name", "limits", "decision"}, "limits file", path);
  Limits out;
  out.path = path;
  if (const YAML::Node d = root["decision"]) ReadDecision(d, path, &out);
  const YAML::Node l = root["limits"];
  if (!l || !l.IsMap() || l.size() == 0) throw Error(path, LineOf(l), "'limits' must be a non-empty map");
  for (const auto& kv : l) out.limits.push_back(ReadLimit(kv.first, kv.second, path));
  return out;
}

}  // namespace gyrocal
