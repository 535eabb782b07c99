#include "calib/accept.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/calibration.h"
#include "calib/error.h"
#include "calib/spec_sections.h"
#include "calib/thermal.h"

namespace gyrocal {

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "PASS";
    case Verdict::kFail: return "FAIL";
    case Verdict::kInconclusive: return "INCONCLUSIVE";
  }
  return "?";
}

int ExitCodeOf(Verdict v) { return v == Verdict::kPass ? 0 : v == Verdict::kFail ? 1 : 3; }

const char* OnWarningName(OnWarning w) { return w == OnWarning::kReport ? "report" : "inconclusive"; }

const char* DecisionRuleName(DecisionRule r) {
  switch (r) {
    case DecisionRule::kThreeWay: return "iso14253";
    case DecisionRule::kGuardedAcceptance: return "guarded_acceptance";
    case DecisionRule::kSimple: return "simple";
  }
  return "?";
}

namespace {

struct FigureKey {
  const char* key;
  const char* unit;
  const char* range;  // its kInputRanges entry: maxima and deviations are never negative
};
constexpr FigureKey kFigureKeys[] = {{"scale_factor_error_ppm", "ppm", "ppm"},
                                     {"nonlinearity_ppm", "ppm", "ppm_not_negative"},
                                     {"nonlinearity_separate_ppm", "ppm", "ppm_not_negative"},
                                     {"asymmetry_ppm", "ppm", "ppm"},
                                     {"bias_repeatability_deg_h", "deg/h", "deg_h_not_negative"},
                                     {"eps_K_repeatability_ppm", "ppm", "ppm_not_negative"}};

// What a limit is judged on.
struct Quantity {
  bool determined = false;
  double value = 0;
  std::optional<double> sigma, upper_bound;
  std::string basis;
  std::string bound_confidence;  // of upper_bound: "68%" or "95%"
  double bound_k = 1.0;          // the coverage factor upper_bound is at (68%: k = 1)
  std::optional<double> upper_bound_k2;  // the bound at k = 2, where the spec carries it
  bool within_noise = false;     // a maximum under three noise floors
  bool held_at_nominal = false;  // undetermined, held at the nominal's value
};

Quantity OfFigure(const Ieee952Figure& f, bool maximum) {
  Quantity q;
  if (f.undetermined) return q;
  q.determined = true;
  q.value = f.value;
  q.sigma = f.sigma;
  if (maximum && f.noise_floor) {
    q.sigma = f.noise_floor;
    q.basis = "a maximum: its noise floor taken as its uncertainty";
    q.within_noise = f.WithinNoise();
  }
  return q;
}

Quantity OfRepeatability(const std::optional<double>& sd, int runs) {
  Quantity q;
  if (!sd || runs < 2) return q;
  q.determined = true;
  q.value = *sd;
  q.sigma = *sd / std::sqrt(2.0 * (runs - 1));  // of a standard deviation over `runs` samples
  q.basis = "standard deviation over " + std::to_string(runs) + " runs, sigma sd/sqrt(2(n-1))";
  return q;
}

Quantity OfEstimate(const Estimate& e);

Quantity QuantityOf(const Spec& spec, const std::string& key) {
  // A g-term a fit's model lacked (the plan's g_sensitivity) is absent from
  // its spec, not a measured 0: not determined by the tests.
  const int k = ParamIndex(key);
  if (spec.fit && k >= 0 && TermAbsent(k, spec.parameters[k])) return Quantity{};
  // The gyro's lag behind the chamber, a parameter of the spec's own (none: not determined).
  if (key == kThermalLag.key) return spec.thermal_lag ? OfEstimate(*spec.thermal_lag) : Quantity{};
  if (const Estimate* e = spec.Find(key)) {
    Quantity q;
    q.determined = !e->undetermined;
    q.value = e->value;
    q.sigma = e->sigma;
    q.upper_bound = e->upper_bound;
    q.upper_bound_k2 = e->upper_bound_k2;
    q.held_at_nominal = e->undetermined && e->held_from == "nominal";
    q.bound_confidence = "68%";  // a noise term's bound: under every point's 68% upper bound
    q.bound_k = 1.0;
    if (e->fixed) q.basis = "held at this value by the user (--fix), not measured; judged on the value";
    if (e->not_significant) {  // held in the model; the fit that included it measured it
      q.value = e->tested_value;
      q.sigma = e->tested_sigma;
      q.basis = "not shown by the data (held); judged on the value and sigma of the fit that included it";
    }
    return q;
  }
  const Ieee952Section* f = spec.ieee952 && !spec.ieee952->undetermined ? &*spec.ieee952 : nullptr;
  if (key == "scale_factor_error_ppm") return f ? OfFigure(f->scale_factor_error_ppm, false) : Quantity{};
  if (key == "nonlinearity_ppm") return f ? OfFigure(f->nonlinearity_ppm, true) : Quantity{};
  if (key == "nonlinearity_separate_ppm") return f ? OfFigure(f->nonlinearity_separate_ppm, true) : Quantity{};
  if (key == "asymmetry_ppm") return f ? OfFigure(f->asymmetry_ppm, false) : Quantity{};
  const int runs = spec.fit ? spec.fit->runs : 0;
  if (key == "bias_repeatability_deg_h") return OfRepeatability(spec.fit ? spec.fit->bias_repeatability_deg_h : std::nullopt, runs);
  if (key == "eps_K_repeatability_ppm") return OfRepeatability(spec.fit ? spec.fit->eps_K_repeatability_ppm : std::nullopt, runs);
  return Quantity{};
}

// The bound's confidence short of the stated coverage: a spec's noise
// bound is at 68% (k = 1); a fit also writes it at k = 2 (upper_bound_k2,
// from the edf of the Allan point that sets it), which AtCoverage takes for
// a coverage_k up to 2. Past that, or in a spec without it, the bound
// cannot show a limit met (conservative); `simple` states no
// coverage and takes the bound as it is.
bool BoundShortOfCoverage(const Quantity& q, const Limits& limits) {
  return limits.rule != DecisionRule::kSimple && limits.coverage_k > q.bound_k + 1e-9;
}

// An undetermined quantity: on its bound, |x| <= bound, where there is one
// at the stated coverage.
// The bound an acceptance at coverage_k judges on: the spec's bound at k = 2
// for 1 < coverage_k <= 2, where it carries one.
Quantity AtCoverage(Quantity q, const Limits& limits) {
  if (q.upper_bound_k2 && limits.rule != DecisionRule::kSimple && limits.coverage_k > 1 + 1e-9 &&
      limits.coverage_k <= 2 + 1e-9) {
    q.upper_bound = q.upper_bound_k2;
    q.bound_k = 2.0;
    q.bound_confidence = "k = 2, 95%";
  }
  return q;
}

void JudgeUndetermined(const Quantity& given, const Limit& lim, const Limits& limits, LimitResult* r) {
  const Quantity q = AtCoverage(given, limits);
  r->determined = false;
  r->upper_bound = q.upper_bound;
  const std::string conf = q.bound_confidence.empty() ? "" : " (" + q.bound_confidence + " confidence)";
  if (q.held_at_nominal) {  // its number is the nominal's: nothing measured to judge
    r->verdict = limits.rule == DecisionRule::kGuardedAcceptance ? Verdict::kFail : Verdict::kInconclusive;
    r->basis = "not determined by the tests: held at the nominal, not measured";
    return;
  }
  const bool inside = q.upper_bound && -*q.upper_bound >= lim.lo && *q.upper_bound <= lim.hi;
  if (inside && !BoundShortOfCoverage(q, limits)) {
    r->verdict = Verdict::kPass;
    r->basis = "not determined by the tests; judged on its upper bound" + conf;
    return;
  }
  r->verdict = limits.rule == DecisionRule::kGuardedAcceptance ? Verdict::kFail : Verdict::kInconclusive;
  if (inside) {
    char k[32];
    std::snprintf(k, sizeof k, "%g", limits.coverage_k);
    r->basis = "not determined by the tests; its upper bound" + conf + " lies inside the limit, but the decision asks "
               "for coverage k = " + k + " and the spec carries no bound at that coverage: not shown to pass";
  } else {
    r->basis = q.upper_bound ? "not determined by the tests; its upper bound" + conf + " does not lie inside the limit"
                             : "not determined by the tests";
  }
}

// P(x outside [lo, hi]) for x ~ N(value, sigma).
double ProbabilityOutside(double value, double sigma, const Limit& lim) {
  const auto below = [&](double b) { return 0.5 * std::erfc((value - b) / (sigma * std::sqrt(2.0))); };
  return (std::isfinite(lim.lo) ? below(lim.lo) : 0.0) + (std::isfinite(lim.hi) ? 1.0 - below(lim.hi) : 0.0);
}

// The verdict of value +/- k sigma against the limit under the rule.
Verdict RuleVerdict(double value, double k_sigma, const Limit& lim, DecisionRule rule) {
  const bool value_inside = value >= lim.lo && value <= lim.hi;
  if (rule == DecisionRule::kSimple) return value_inside ? Verdict::kPass : Verdict::kFail;
  const bool interval_inside = value - k_sigma >= lim.lo && value + k_sigma <= lim.hi;
  if (interval_inside) return Verdict::kPass;
  if (rule == DecisionRule::kGuardedAcceptance) return Verdict::kFail;
  const bool interval_outside = value + k_sigma < lim.lo || value - k_sigma > lim.hi;
  return interval_outside ? Verdict::kFail : Verdict::kInconclusive;
}

void JudgeValue(const Quantity& q, const Limit& lim, const Limits& limits, LimitResult* r) {
  r->value = q.value;
  r->sigma = q.sigma;
  r->basis = q.basis;
  r->margin = std::min(r->value - lim.lo, lim.hi - r->value);
  const bool with_sigma = r->sigma && *r->sigma > 0;
  if (with_sigma) {
    r->margin_sigmas = r->margin / *r->sigma;
    r->probability_outside = ProbabilityOutside(r->value, *r->sigma, lim);
  }
  if (!with_sigma) {
    // Judged on the value alone, PASS or FAIL, and said so; with
    // --require-sigma neither is decided.
    const bool inside = r->value >= lim.lo && r->value <= lim.hi;
    r->verdict = limits.require_sigma ? Verdict::kInconclusive : inside ? Verdict::kPass : Verdict::kFail;
    r->basis = limits.require_sigma ? "no uncertainty, and --require-sigma asks for one"
               : q.basis.empty()    ? "no uncertainty, judged on the value"
                                    : q.basis;
  } else {
    r->verdict = RuleVerdict(r->value, limits.coverage_k * *r->sigma, lim, limits.rule);
  }
  if (q.within_noise && r->verdict == Verdict::kFail) {
    r->verdict = Verdict::kInconclusive;
    r->basis += "; within its noise floor (under three floors), so it shows no more than the noise: never FAIL";
  }
}

}  // namespace

namespace {

struct ThermalKey {
  const char* key;
  const char* unit;
  const char* range;  // its kInputRanges entry
  ThermalCurveKind kind;
};
constexpr ThermalKey kThermalKeys[] = {
    {"bias_over_temperature_deg_h", "deg/h", "deg_h", ThermalCurveKind::kBias},
    {"scale_factor_error_over_temperature_ppm", "ppm", "ppm", ThermalCurveKind::kScaleFactorError}};

const ThermalKey* ThermalKeyOf(const std::string& key) {
  for (const ThermalKey& t : kThermalKeys)
    if (key == t.key) return &t;
  return nullptr;
}

std::string Degrees(double T_C) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", T_C);
  return b;
}

// The distance of the interval value +/- k sigma to the limit's nearer
// bound, inside > 0: the smaller, the worse the point.
double GuardedMargin(const ThermalCurvePoint& p, double k, const Limit& lim) {
  const double ks = p.sigma ? k * *p.sigma : 0.0;
  return std::min(p.value - ks - lim.lo, lim.hi - p.value - ks);
}

int VerdictRank(Verdict v) { return v == Verdict::kFail ? 2 : v == Verdict::kInconclusive ? 1 : 0; }

// The temperature of the curve's worst point over the limit's range (see
// IsThermalLimitKey).
double WorstTemperature(const ThermalCurve& c, const Limit& lim, const Limits& limits) {
  const double k = limits.rule == DecisionRule::kSimple || !c.has_sigma ? 0.0 : limits.coverage_k;
  const double T0 = (*lim.T_range_C)[0], T1 = (*lim.T_range_C)[1];
  const auto margin = [&](double T) { return GuardedMargin(c.At(T), k, lim); };
  const auto verdict = [&](double T) {
    const ThermalCurvePoint p = c.At(T);
    return VerdictRank(RuleVerdict(p.value, p.sigma ? limits.coverage_k * *p.sigma : 0.0, lim, limits.rule));
  };
  constexpr int kGrid = 400;
  int worst = 0, worst_verdict = 0;
  double worst_margin = INFINITY;
  for (int i = 0; i <= kGrid; ++i) {
    const double T = T0 + (T1 - T0) * i / kGrid, m = margin(T);
    worst_verdict = std::max(worst_verdict, verdict(T));
    if (m < worst_margin) worst_margin = m, worst = i;
  }
  // Golden section on the margin between the worst grid point's neighbours.
  double a = T0 + (T1 - T0) * std::max(0, worst - 1) / kGrid, b = T0 + (T1 - T0) * std::min(kGrid, worst + 1) / kGrid;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (margin(x1) < margin(x2))
      b = x2;
    else
      a = x1;
  }
  double T_worst = T0 + (T1 - T0) * worst / kGrid;
  if (margin(0.5 * (a + b)) < worst_margin) T_worst = 0.5 * (a + b);
  if (verdict(T_worst) >= worst_verdict) return T_worst;
  for (int i = 0; i <= kGrid; ++i)  // a worse verdict elsewhere (a wide interval wholly outside)
    if (const double T = T0 + (T1 - T0) * i / kGrid; verdict(T) == worst_verdict) return T;
  return T_worst;
}

// Whether the limit's range lies within the temperatures the fit saw; the
// reason when it does not.
std::string ExtrapolationOf(const Spec& spec, const Limit& lim) {
  const auto span = FitTemperatureSpan_C(spec);
  if (!span) return "the spec does not give the temperatures its fit saw: the range is not shown to be covered";
  const double T0 = (*lim.T_range_C)[0], T1 = (*lim.T_range_C)[1];
  if (T0 >= (*span)[0] - kExtrapolationTolerance_C && T1 <= (*span)[1] + kExtrapolationTolerance_C) return "";
  return "extrapolated: the range [" + Degrees(T0) + ", " + Degrees(T1) + "] degC reaches beyond the temperatures " +
         "the fit saw, [" + Degrees((*span)[0]) + ", " + Degrees((*span)[1]) + "] degC";
}

void JudgeThermalUndetermined(const ThermalCurve& c, const Limits& limits, LimitResult* r) {
  r->determined = false;
  r->verdict = limits.rule == DecisionRule::kGuardedAcceptance ? Verdict::kFail : Verdict::kInconclusive;
  r->basis = c.Determined() ? std::string("no T_range_C: the limit names no temperatures to judge")
                            : "not determined by the tests: its term " + c.undetermined_term +
                                  (c.untested ? " has no sigma and no test in the spec (not shown to be tested)"
                                              : " is undetermined") +
                                  (c.held_at_nominal ? " (held at the nominal, not measured)" : "");
}

// A thermal limit (IsThermalLimitKey) judged on one spec, into a's results.
void JudgeThermalInto(const Spec& spec, Limit lim, const std::string& key, const Limits& limits, Acceptance* a) {
  const ThermalKey* t = ThermalKeyOf(lim.key);
  lim.key = key;
  LimitResult r;
  r.limit = lim;
  const ThermalCurve c = ThermalCurveOf(spec, t->kind);
  if (!c.Determined() || !lim.T_range_C) {
    JudgeThermalUndetermined(c, limits, &r);
    a->results.push_back(r);
    return;
  }
  const double T = WorstTemperature(c, lim, limits);
  const ThermalCurvePoint p = c.At(T);
  Quantity q;
  q.determined = true;
  q.value = p.value;
  q.sigma = p.sigma;
  q.basis = c.basis;
  JudgeValue(q, lim, limits, &r);
  r.worst_temp_C = T;
  std::string basis = "worst point of the fitted curve over [" + Degrees((*lim.T_range_C)[0]) + ", " +
                      Degrees((*lim.T_range_C)[1]) + "] degC at T = " + Degrees(std::round(T * 100) / 100) +
                      " degC" + (c.covariance_terms.empty() ? "" : ", its sigma from the covariance");
  if (!r.basis.empty()) basis += "; " + r.basis;
  const std::string extrapolation = ExtrapolationOf(spec, lim);
  if (!extrapolation.empty()) {
    basis += "; " + extrapolation;
    if (r.verdict == Verdict::kPass)
      r.verdict = limits.rule == DecisionRule::kGuardedAcceptance ? Verdict::kFail : Verdict::kInconclusive;
  }
  r.basis = basis;
  a->results.push_back(r);
}

}  // namespace

bool IsThermalLimitKey(const std::string& key) { return ThermalKeyOf(key) != nullptr; }

const char* FigureKeyUnit(const std::string& key) {
  for (const FigureKey& f : kFigureKeys)
    if (key == f.key) return f.unit;
  if (const ThermalKey* t = ThermalKeyOf(key)) return t->unit;
  return nullptr;
}

namespace {

// The limit judged on one quantity, into a's results, under `key`.
void JudgeInto(const Quantity& q, Limit lim, const std::string& key, const Limits& limits, Acceptance* a) {
  lim.key = key;
  LimitResult r;
  r.limit = lim;
  if (q.determined)
    JudgeValue(q, lim, limits, &r);
  else
    JudgeUndetermined(q, lim, limits, &r);
  if (!q.basis.empty() && r.basis.empty()) r.basis = q.basis;
  a->results.push_back(r);
}

// FAIL when any row fails, else INCONCLUSIVE when any is, else PASS.
void SetOverall(Acceptance* a) {
  bool any_fail = false, any_inconclusive = false;
  for (const LimitResult& r : a->results) {
    any_fail = any_fail || r.verdict == Verdict::kFail;
    any_inconclusive = any_inconclusive || r.verdict == Verdict::kInconclusive;
  }
  a->overall = any_fail ? Verdict::kFail : any_inconclusive ? Verdict::kInconclusive : Verdict::kPass;
}

Quantity OfEstimate(const Estimate& e) {
  Spec s;
  s.parameters[0] = e;
  return QuantityOf(s, kParams[0].key);
}

// One gyro's quantity for a key in the triad's names.
Quantity TriadAxisQuantity(const TriadSpec& t, int axis, const std::string& key) {
  const int k = SingleParamOfTriadKey(axis, key);
  if (k == ParamIndex("theta_y_mrad") || k == ParamIndex("theta_x_mrad"))
    return OfEstimate(IaEstimates(t.axes[axis])[k == ParamIndex("theta_y_mrad") ? 0 : 1]);
  return QuantityOf(t.axes[axis], k >= 0 ? kParams[k].key : key);
}

// How bad a verdict is, to pick a limit's worst row.
int Severity(Verdict v) { return v == Verdict::kFail ? 2 : v == Verdict::kInconclusive ? 1 : 0; }

// A linear g-term in deg/s/g, its key in the row's basis.
Quantity GTermQuantity(const Estimate& e, int axis, int k) {
  Quantity q = OfEstimate(e);
  q.value /= 3600.0;
  if (q.sigma) *q.sigma /= 3600.0;
  if (q.upper_bound) *q.upper_bound /= 3600.0;
  q.basis = std::string("of the linear g-terms, the one of worst verdict (the largest among equals): ") +
            kTriadAxisNames[axis] + "." + TriadKey(axis, k);
  return q;
}

}  // namespace

// The largest linear g-term lies within the limit only when every term
// does: each is judged, and the row is the worst verdict's term (FAIL, then
// INCONCLUSIVE), the largest |g| (or bound) among equals. Judging the term
// of largest value alone passed a 25 +/- 80 deg/h/g beside a 30 +/- 1.
// A term absent from a fitted spec beside present ones (a key missing where
// the model has g-terms) is not determined: the row cannot pass on the
// others. A nominal's absent term is its written 0, as one gyro's is.
static void JudgeLargestGTerm(const TriadSpec& t, const Limit& lim, const Limits& limits, Acceptance* a) {
  bool any = false;
  for (int i = 0; i < kTriadAxes; ++i)
    for (int k = kFirstGParam; k < kFirstGParam + kNumGTerms; ++k) any = any || !TermAbsent(k, t.axes[i].parameters[k]);
  std::optional<LimitResult> worst;
  double worst_size = -1;
  for (int i = 0; i < kTriadAxes && any; ++i)
    for (int k = kFirstGParam; k < kFirstGParam + kNumGTerms; ++k) {
      Estimate e = t.axes[i].parameters[k];
      if (TermAbsent(k, e) && !t.axes[i].fit) continue;
      if (TermAbsent(k, e)) e.undetermined = true;
      const Quantity q = GTermQuantity(e, i, k);
      Acceptance one;
      JudgeInto(q, lim, lim.key, limits, &one);
      const LimitResult& r = one.results.front();
      const double size = q.determined ? std::abs(q.value) : q.upper_bound ? *q.upper_bound : INFINITY;
      const int d = worst ? Severity(r.verdict) - Severity(worst->verdict) : 1;
      if (d < 0 || (d == 0 && size <= worst_size)) continue;
      worst = r;
      worst_size = size;
    }
  if (worst) a->results.push_back(*worst);
  else JudgeInto(Quantity{}, lim, lim.key, limits, a);  // no g-term: not determined
}

// A verdict on no row at all would be a PASS of nothing.
static void RequireJudged(const Limits& limits, const Acceptance& a) {
  if (a.results.empty())
    throw Error(limits.path, 0, "no limit of this file names a quantity of the spec: nothing to judge");
}

// A PASS that rests on values without a sigma (a nominal's or a
// datasheet's, a value held by --fix) is no measurement's: said in the
// overall line, with the option that makes such rows INCONCLUSIVE.
static void NoteUnmeasuredPass(Acceptance* a) {
  if (a->overall != Verdict::kPass) return;
  const auto unmeasured = std::count_if(a->results.begin(), a->results.end(), [](const LimitResult& r) {
    return r.verdict == Verdict::kPass && r.determined && !r.sigma;
  });
  if (unmeasured == 0) return;
  const bool one = unmeasured == 1;
  a->overall_note = std::to_string(unmeasured) + " of " + std::to_string(a->results.size()) +
                    (a->results.size() == 1 ? " row" : " rows") +
                    (one ? " passes on a value" : " pass on values") +
                    " without a sigma, not on a measurement (--require-sigma makes " + (one ? "it" : "them") +
                    " INCONCLUSIVE)";
}

// The spec's warnings under decision.on_warning: listed always; a PASS
// resting on data the fit warned about becomes INCONCLUSIVE unless the
// limits say `report`.
static void ApplyWarnings(const std::vector<std::string>& warnings, const Limits& limits, Acceptance* a) {
  a->warnings = warnings;
  if (warnings.empty() || limits.on_warning != OnWarning::kInconclusive || a->overall != Verdict::kPass) return;
  a->overall = Verdict::kInconclusive;
  a->overall_reason = "the spec carries " + std::to_string(warnings.size()) + " warning" +
                      (warnings.size() == 1 ? "" : "s") + " (decision.on_warning: inconclusive): ";
  for (size_t i = 0; i < warnings.size(); ++i) a->overall_reason += (i ? "; " : "") + warnings[i];
}

Acceptance Judge(const Spec& spec, const Limits& limits) {
  Acceptance a;
  for (const Limit& lim : limits.limits) {
    // A triad's key judges nothing of one gyro: refused, as JudgeTriad
    // refuses a single gyro's key, never an INCONCLUSIVE "not determined".
    if (IsTriadLimitKey(lim.key)) {
      const size_t dot = lim.key.find('.');
      const std::string rest = dot == std::string::npos ? "" : lim.key.substr(dot + 1);
      throw Error(limits.path, lim.line,
                  "limit '" + lim.key + "' names a triad's quantity, and the spec is a single gyro's: " +
                      (rest.empty() ? std::string("judge it against a triad's spec")
                                    : "name the gyro's own, " + rest + ", or judge a triad's spec") +
                      "; nothing judged");
    }
    if (IsThermalLimitKey(lim.key))
      JudgeThermalInto(spec, lim, lim.key, limits, &a);
    else
      JudgeInto(QuantityOf(spec, lim.key), lim, lim.key, limits, &a);
  }
  RequireJudged(limits, a);
  SetOverall(&a);
  ApplyWarnings(SpecWarnings(spec), limits, &a);
  NoteUnmeasuredPass(&a);
  return a;
}

// Whether gyro `axis` has the quantity `rest` (a key after "x." or "all."):
// a noise term or figure every gyro has, or a parameter in this gyro's
// names (gyro x has ia_Y and ia_Z, no ia_X).
static bool AxisHasKey(int axis, const std::string& rest) {
  return NoiseIndexOf(rest) >= 0 || FigureKeyUnit(rest) || SingleParamOfTriadKey(axis, rest) >= 0;
}

bool IsTriadLimitKey(const std::string& key) {
  if (key == "inter_axis_angle_deg" || key == "g_sensitivity_deg_s_per_g") return true;
  const size_t dot = key.find('.');
  if (dot == std::string::npos) return false;
  const std::string axis = key.substr(0, dot), rest = key.substr(dot + 1);
  if (axis != "all" && TriadAxisIndex(axis) < 0) return false;
  for (int i = 0; i < kTriadAxes; ++i)
    if ((axis == "all" || TriadAxisIndex(axis) == i) && AxisHasKey(i, rest)) return true;
  return false;
}

std::optional<NumberRange> LimitKeyRange(const std::string& key) {
  const int p = ParamIndex(key), n = NoiseIndexOf(key);
  if (p >= 0) return ParamLoadRange(p);
  if (n >= 0) return NoiseLoadRange(n);
  for (const FigureKey& f : kFigureKeys)
    if (key == f.key) return InputRange(f.range);
  if (const ThermalKey* t = ThermalKeyOf(key)) return InputRange(t->range);
  if (key == "inter_axis_angle_deg") return InputRange("inter_axis_angle_deg");
  if (key == "g_sensitivity_deg_s_per_g") return InputRange("deg_s_per_g");
  if (key == kThermalLag.key) return NumberRange{kThermalLag.key, 0, kThermalLag.load_max, false, kThermalLag.unit};
  const size_t dot = key.find('.');
  if (dot == std::string::npos || !IsTriadLimitKey(key)) return std::nullopt;
  const std::string rest = key.substr(dot + 1);
  if (const auto r = LimitKeyRange(rest)) return r;
  for (int i = 0; i < kTriadAxes; ++i)  // a triad's name of a parameter (ia_Y_mrad)
    if (const int k = SingleParamOfTriadKey(i, rest); k >= 0) return ParamLoadRange(k);
  return std::nullopt;
}

Acceptance Judge(const Calibration& c, const Limits& limits) {
  return c.sensor == Sensor::kSingle ? Judge(c.gyro, limits) : JudgeTriad(c.triad, limits);
}

Acceptance JudgeTriad(const TriadSpec& t, const Limits& limits) {
  Acceptance a;
  const char* pairs[] = {"xy", "xz", "yz"};
  for (const Limit& lim : limits.limits) {
    if (lim.key == "inter_axis_angle_deg") {
      for (int p = 0; p < 3; ++p)
        JudgeInto(OfEstimate(t.inter_axis_angles_deg[p]), lim, std::string("inter_axis_angle_") + pairs[p] + "_deg",
                  limits, &a);
      continue;
    }
    if (lim.key == "g_sensitivity_deg_s_per_g") {
      JudgeLargestGTerm(t, lim, limits, &a);
      continue;
    }
    // A single gyro's key judges nothing of a triad: refused, never a PASS
    // of an empty table.
    if (!IsTriadLimitKey(lim.key))
      throw Error(limits.path, lim.line,
                  "limit '" + lim.key + "' names a single gyro's quantity, and the spec is a triad's (or an IMU's): "
                  "name each gyro's, x." + lim.key + ", or every gyro's, all." + lim.key + "; nothing judged");
    const size_t dot = lim.key.find('.');
    const std::string axis = lim.key.substr(0, dot), rest = lim.key.substr(dot + 1);
    for (int i = 0; i < kTriadAxes; ++i)  // "all." names each gyro that has the quantity
      if (axis == "all" ? AxisHasKey(i, rest) : TriadAxisIndex(axis) == i) {
        const std::string name = std::string(kTriadAxisNames[i]) + "." + rest;
        if (IsThermalLimitKey(rest)) {
          Limit one = lim;
          one.key = rest;
          JudgeThermalInto(t.axes[i], one, name, limits, &a);
        } else {
          JudgeInto(TriadAxisQuantity(t, i, rest), lim, name, limits, &a);
        }
      }
  }
  RequireJudged(limits, a);
  SetOverall(&a);
  ApplyWarnings(TriadWarnings(t), limits, &a);
  NoteUnmeasuredPass(&a);
  return a;
}

}  // namespace gyrocal
