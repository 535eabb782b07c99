#include "estimators/plan_design.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <cstdio>
#include <map>

#include "calib/error.h"
#include "calib/frames.h"
#include "calib/params.h"

namespace gyrocal {

int LimitsAtPlan::Decided() const {
  return static_cast<int>(std::count_if(limits.begin(), limits.end(), [](const LimitPrediction& l) { return l.decided; }));
}

namespace {

Estimate Fresh(double value) {
  Estimate e;
  e.value = value;
  return e;
}

// The nominal with plan check's sigmas: what a fit of the plan would report
// for a unit at the nominal.
Spec PredictedSpec(const PlanCheck& check, const Spec& nominal) {
  Spec s = nominal;
  s.covariance.reset();  // a fitted nominal's: its own data's, not the plan's (the angles' sigmas rest on it)
  for (int k = 0; k < kNumParams; ++k) {
    Estimate& e = s.parameters[k];
    e = Fresh(e.value);
    const std::optional<double>& sigma = check.sigma_combined[k] ? check.sigma_combined[k]
                                         : check.sigma[k]        ? check.sigma[k]
                                                                 : check.sigma_all_terms[k];
    e.fixed = check.fixed[k];
    if (sigma) e.sigma = sigma;
    else if (!e.fixed) e.undetermined = true;
  }
  for (int k = 0; k < kNoiseSize; ++k) {
    Estimate& e = s.noise[k];
    e = Fresh(e.value);
    if (check.noise && !(*check.noise)[k].undetermined) e.sigma = (*check.noise)[k].sigma;
    else e.undetermined = true;
    if (check.noise) e.upper_bound = (*check.noise)[k].upper_bound;
  }
  return s;
}

double MarginOf(double v, const Limit& lim) { return std::min(v - lim.lo, lim.hi - v); }

// One row at its predicted estimate (none: a figure of the fit, which plan
// design does not predict), with `verdict` the limits' rule's.
LimitPrediction RowPrediction(const Limit& limit, Verdict verdict, const std::optional<Estimate>& e, double k) {
  LimitPrediction p;
  p.limit = limit;
  p.verdict = verdict;
  if (!e) {
    p.designable = false;
    p.why = "a figure of the fit: plan design predicts parameters and noise terms only";
    return p;
  }
  p.nominal = e->value;
  p.sigma = e->sigma;
  p.margin = MarginOf(p.nominal, p.limit);
  if (std::abs(p.margin) <= 1e-12 * std::max(1.0, std::abs(p.nominal))) {  // on the bound, to round-off
    p.designable = false;
    p.why = "the nominal lies on the limit: no sigma decides it";
  } else if (e->fixed) {
    p.designable = false;
    p.why = "held by the fit's term settings (fit.fix): judged on the value, no test measures it";
  }
  if (p.sigma) p.ratio = k * *p.sigma / std::abs(p.margin);
  p.decided = p.designable && p.sigma && p.ratio < 1;
  return p;
}

// The rows' count of undetermined limits and their worst ratio.
void Tally(LimitsAtPlan* out) {
  out->undetermined = 0;
  out->worst = 0;
  for (const LimitPrediction& p : out->limits) {
    if (p.designable && !p.sigma) ++out->undetermined;
    if (p.designable && p.sigma) out->worst = std::max(out->worst, p.ratio);
  }
}

std::optional<Estimate> Found(const Estimate* e) { return e ? std::optional<Estimate>(*e) : std::nullopt; }

// What a triad's row `name` judges in the predicted triad: a gyro's
// parameter in the triad's names (an ia angle as accept takes it), a noise
// term or an inter-axis angle; none for a figure.
std::optional<Estimate> TriadRowEstimate(const TriadSpec& t, const std::string& name) {
  static const char* kPairs[] = {"xy", "xz", "yz"};
  for (int p = 0; p < 3; ++p)
    if (name == std::string("inter_axis_angle_") + kPairs[p] + "_deg") return t.inter_axis_angles_deg[p];
  const size_t dot = name.find('.');
  const int axis = dot == std::string::npos ? -1 : TriadAxisIndex(name.substr(0, dot));
  if (axis < 0) return std::nullopt;
  const std::string rest = name.substr(dot + 1);
  const Spec& gyro = t.axes[axis];
  const int k = SingleParamOfTriadKey(axis, rest);
  if (k == ParamIndex("theta_y_mrad") || k == ParamIndex("theta_x_mrad")) {
    Estimate ia = IaEstimates(gyro)[k == ParamIndex("theta_y_mrad") ? 0 : 1];
    ia.fixed = gyro.parameters[k].fixed;
    return ia;
  }
  if (k >= 0) return gyro.parameters[k];
  return Found(IsThermalLimitKey(rest) ? nullptr : gyro.Find(rest));
}

// The largest g-term's row: every linear g-term judged (deg/s/g), the row
// the one furthest from a decision (held, then undetermined, then the
// largest ratio), as accept's row is the worst verdict's term.
LimitPrediction LargestGTermRow(const TriadSpec& t, const LimitResult& r, double k) {
  std::optional<LimitPrediction> worst;
  const auto rank = [](const LimitPrediction& p) {
    return !p.designable ? INFINITY : !p.sigma ? std::numeric_limits<double>::max() : p.ratio;
  };
  for (const Spec& gyro : t.axes)
    for (int g = kFirstGParam; g < kFirstGParam + kNumGTerms; ++g) {
      if (TermAbsent(g, gyro.parameters[g])) continue;
      Estimate e = gyro.parameters[g];
      e.value /= 3600;
      if (e.sigma) *e.sigma /= 3600;
      LimitPrediction p = RowPrediction(r.limit, r.verdict, e, k);
      if (!worst || rank(p) > rank(*worst)) worst = std::move(p);
    }
  if (worst) return *worst;
  Estimate none;
  none.undetermined = true;
  return RowPrediction(r.limit, r.verdict, none, k);
}

}  // namespace

LimitsAtPlan JudgeAtPlan(const PlanCheck& check, const Spec& nominal, const Limits& limits) {
  const Spec predicted = PredictedSpec(check, nominal);
  const Acceptance a = Judge(predicted, limits);
  if (a.results.size() != limits.limits.size()) throw Error("plan design: a limit judged as several rows");
  LimitsAtPlan out;
  for (size_t i = 0; i < limits.limits.size(); ++i)
    out.limits.push_back(
        RowPrediction(limits.limits[i], a.results[i].verdict, Found(predicted.Find(limits.limits[i].key)),
                      limits.coverage_k));
  Tally(&out);
  return out;
}

LimitsAtPlan JudgeAtTriadPlan(const std::array<PlanCheck, kTriadAxes>& checks, const TriadSpec& nominal,
                              const Limits& limits) {
  TriadSpec predicted = nominal;
  for (int i = 0; i < kTriadAxes; ++i) predicted.axes[i] = PredictedSpec(checks[i], nominal.axes[i]);
  DeriveTriadTerms(&predicted);  // the inter-axis angles at the predicted sigmas
  predicted.warnings.clear();
  const Acceptance a = JudgeTriad(predicted, limits);
  LimitsAtPlan out;
  for (const LimitResult& r : a.results)
    out.limits.push_back(r.limit.key == "g_sensitivity_deg_s_per_g"
                             ? LargestGTermRow(predicted, r, limits.coverage_k)
                             : RowPrediction(r.limit, r.verdict, TriadRowEstimate(predicted, r.limit.key),
                                             limits.coverage_k));
  Tally(&out);
  return out;
}

double PlanTime_s(const Plan& plan, const LabEquipment& equipment) {
  double t = 0;
  for (const Station& st : plan.stations) t += st.duration_s;
  if (!plan.stations.empty()) t += equipment.move_s * static_cast<double>(plan.stations.size() - 1);
  return t;
}

namespace {

enum class TriadStart { kNo, kForSeveralGyros, kAlways };  // Block::triad_start

// A group of stations whose dwell (duration after settling) is chosen
// together: a +/- rate pair, a pair of opposite positions, the Allan
// station, or (with a base plan) the stations the base runs alike.
struct Block {
  std::vector<Station> stations;  // duration_s is set from dwell_s
  std::string reason;
  double dwell_s = 0;             // 0: not in the plan
  double start_dwell_s = 60;
  bool allan = false;
  // A triad's blocks the search starts with. A still pair about each axis
  // always: without one the g-terms along that axis are undetermined and
  // sit in the biases (an x.bias-only design of one drift station fitted a
  // bias of 100 with an x.g_X of 200 deg/h/g as 302 +/- 7, and passed). The
  // largest-rate pair about each axis where rows rest on several gyros (an
  // inter-axis angle, the largest g-term), which no one block determines.
  TriadStart triad_start = TriadStart::kNo;
};

// A station of the plan's mount a1 along dir1, a2 along dir2 (L); a
// triad's mount names the unit's axes X, Y, Z (the columns 0, 1, 2 the
// case axes IRX, IRY, IRA are of one gyro's).
Station MakeStation(const std::string& id, const char* dir1, const char* dir2, CaseAxis a1, CaseAxis a2,
                    double rate_deg_s, double settle_s, bool unit_axes = false) {
  Station st;
  st.id = id;
  std::string why;
  const std::optional<Eigen::Matrix3d> C = MountRotation(a1, *DirectionInL(dir1), a2, *DirectionInL(dir2), &why);
  if (!C) throw Error("plan design: mount " + std::string(dir1) + "/" + dir2 + ": " + why);
  st.C_L_RA0 = *C;
  const auto name = [&](CaseAxis a) { return unit_axes ? kUnitAxisNames[static_cast<int>(a)] : CaseAxisName(a); };
  st.mount_text = std::string(name(a1)) + " " + dir1 + ", " + name(a2) + " " + dir2;
  st.table_rate_deg_s = rate_deg_s;
  st.settle_s = settle_s;
  return st;
}

std::string RateText(double r) {
  char t[32];
  std::snprintf(t, sizeof t, "%g", r);
  return t;
}

// The table's pairs of +/- rates, IRA up: the candidate set 1, 10, 100, 300,
// 1000 deg/s within the table's largest rate, and that rate itself.
std::vector<double> TableRates(const LabEquipment& eq) {
  std::vector<double> rates = {eq.max_rate_deg_s};
  for (double r : {1000.0, 300.0, 100.0, 10.0, 1.0})
    if (r < eq.max_rate_deg_s) rates.push_back(r);
  return rates;
}

void AddRatePairs(const LabEquipment& eq, std::vector<Block>* out) {
  if (!(eq.max_rate_deg_s > 0) || !eq.AllowsPosition("up")) return;
  for (double r : TableRates(eq)) {
    Block b;
    for (double s : {1.0, -1.0})
      b.stations.push_back(MakeStation(std::string("rate") + (s > 0 ? "+" : "-") + RateText(r), "up", "east",
                                       CaseAxis::kIRA, CaseAxis::kIRX, s * r, eq.settle_s));
    b.reason = "IRA up at +/-" + RateText(r) + " deg/s: the scale factor (the pair's difference) and the bias (its mean)";
    out->push_back(b);
  }
}

// IRX up and IRY up at +/- the largest rate: theta_y and theta_x, which an
// IRA-up station cannot see.
void AddMisalignmentPairs(const LabEquipment& eq, std::vector<Block>* out) {
  if (!(eq.max_rate_deg_s > 0)) return;
  const double r = eq.max_rate_deg_s;
  struct Mount { const char* id; const char* up_axis_dir; const char* ira; CaseAxis a1, a2; const char* d2; const char* what; };
  // IRX up, IRY north puts IRA west; IRY up, IRA east.
  for (const Mount m : {Mount{"irx-up", "up", "west", CaseAxis::kIRX, CaseAxis::kIRY, "north", "theta_y"},
                        Mount{"iry-up", "up", "east", CaseAxis::kIRY, CaseAxis::kIRA, "east", "theta_x"}}) {
    if (!eq.AllowsPosition(m.ira)) continue;
    Block b;
    for (double s : {1.0, -1.0})
      b.stations.push_back(MakeStation(std::string(m.id) + (s > 0 ? "+" : "-") + RateText(r), m.up_axis_dir, m.d2,
                                       m.a1, m.a2, s * r, eq.settle_s));
    b.reason = std::string(m.id) + " at +/-" + RateText(r) + " deg/s: the table rate across IRA shows " + m.what;
    out->push_back(b);
  }
}

// IRA up and down, still: the Earth rate cancels in the mean (the bias).
void AddStaticPair(const LabEquipment& eq, std::vector<Block>* out) {
  if (!eq.AllowsPosition("up") || !eq.AllowsPosition("down")) return;
  Block b;
  b.stations.push_back(MakeStation("static-up", "up", "east", CaseAxis::kIRA, CaseAxis::kIRX, 0, eq.settle_s));
  b.stations.push_back(MakeStation("static-down", "down", "east", CaseAxis::kIRA, CaseAxis::kIRX, 0, eq.settle_s));
  b.reason = "IRA up and down, still: the bias from the mean, the Earth rate's vertical part from the difference";
  out->push_back(b);
}

Block AllanBlock(const LabEquipment& eq) {
  const char* ira = eq.AllowsPosition("up") ? "up" : eq.positions.front().c_str();
  const char* irx = std::string(ira) == "up" || std::string(ira) == "down" ? "east" : "up";
  Block b;
  b.stations.push_back(MakeStation("drift", ira, irx, CaseAxis::kIRA, CaseAxis::kIRX, 0, eq.settle_s));
  b.stations.back().allan = true;
  b.allan = true;
  b.start_dwell_s = 600;
  b.reason = "static drift (allan: true): its length sets the noise terms' sigmas (B shows only past its tau)";
  return b;
}

// A triad's candidates: about each unit axis up (the next axis north), the
// table's +/- rate pairs (that gyro's scale factor and bias, the other two
// gyros' ia angles about the axis) and the axis up and down still (the
// biases beside the g-terms along it, gravity's sign turned); the Allan
// station X up, where the limits name a noise term.
void AddTriadBlocks(const LabEquipment& eq, bool noise, std::vector<Block>* out) {
  const bool up = eq.AllowsPosition("up"), down = eq.AllowsPosition("down");
  for (int a = 0; a < kTriadAxes; ++a) {
    const CaseAxis A = static_cast<CaseAxis>(a), B = static_cast<CaseAxis>((a + 1) % kTriadAxes);
    const std::string X = kUnitAxisNames[a], x = kTriadAxisNames[a];
    for (double r : up && eq.max_rate_deg_s > 0 ? TableRates(eq) : std::vector<double>{}) {
      Block b;
      for (double s : {1.0, -1.0})
        b.stations.push_back(MakeStation(x + "-up" + (s > 0 ? "+" : "-") + RateText(r), "up", "north", A, B, s * r,
                                         eq.settle_s, true));
      b.reason = X + " up at +/-" + RateText(r) + " deg/s: gyro " + x + "'s scale factor and bias, the other gyros' " +
                 "ia angles about " + X;
      if (r == eq.max_rate_deg_s) b.triad_start = TriadStart::kForSeveralGyros;
      out->push_back(b);
    }
    if (!up || !down) continue;
    Block b;
    for (const char* dir : {"up", "down"})
      b.stations.push_back(MakeStation(x + "-" + dir, dir, "north", A, B, 0, eq.settle_s, true));
    b.reason = X + " up and down, still: the biases beside the g-terms along " + X;
    b.triad_start = TriadStart::kAlways;
    out->push_back(b);
  }
  if (!noise) return;
  Block allan;
  allan.stations.push_back(MakeStation("drift", up ? "up" : "down", "north", CaseAxis::kIRX, CaseAxis::kIRY, 0,
                                       eq.settle_s, true));
  allan.stations.back().allan = true;
  allan.allan = true;
  allan.start_dwell_s = 600;
  allan.reason = "static drift (allan: true): its length sets every gyro's noise terms' sigmas";
  out->push_back(allan);
}

// Whether a triad's limits have a row that rests on several gyros.
bool NeedsEveryAxis(const Limits& limits) {
  return std::any_of(limits.limits.begin(), limits.limits.end(), [](const Limit& l) {
    return l.key == "inter_axis_angle_deg" || l.key == "g_sensitivity_deg_s_per_g";
  });
}

// A limit key's quantity of one gyro: after a triad's "x." or "all.".
std::string GyroPart(const std::string& key) {
  const size_t dot = key.find('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

bool AnyNoiseLimit(const Limits& limits) {
  for (const Limit& l : limits.limits)
    if (NoiseIndexOf(GyroPart(l.key)) >= 0) return true;
  return false;
}

// Whether a nominal has noise that correlates the bins (anything beyond N
// and Q): a fit without a nominal weighs the bins by their own scatter,
// which a few short stations cannot show it in, and its sigmas then rest
// on white noise alone (an x.bias-only design: 2.6 deg/h off, sigma 0.3,
// against the 3.9 predicted). An Allan station gives the fit that noise.
bool CorrelatedNoise(const std::vector<const Spec*>& gyros) {
  for (const Spec* s : gyros)
    for (int k = 0; k < kNoiseSize; ++k)
      if (k != kN_deg_rt_h && k != kQ_arcsec && s->noise[k].value > 0) return true;
  return false;
}

// Groups of a base plan's stations run alike (mount, |rate|, temperature,
// ramp, allan): each group's dwell is chosen, its stations kept.
std::vector<Block> BaseBlocks(const Plan& base) {
  std::map<std::string, size_t> index;
  std::vector<Block> out;
  for (const Station& st : base.stations) {
    char key[400];
    std::snprintf(key, sizeof key, "%s|%.9g|%.9g|%.9g|%d", st.mount_text.c_str(), std::abs(st.table_rate_deg_s),
                  st.temp_C, st.temp_ramp_C_per_min, st.allan ? 1 : 0);
    auto [it, added] = index.emplace(key, out.size());
    if (added) {
      out.emplace_back();
      out.back().allan = st.allan;
      out.back().reason = "from the base plan";
      out.back().dwell_s = st.duration_s - st.settle_s;  // as given, for the comparison
    }
    out[it->second].stations.push_back(st);
  }
  for (Block& b : out) b.start_dwell_s = std::min(b.dwell_s, b.allan ? 600.0 : 60.0);
  return out;
}

// The samples a bin needs for its predicted temperatures to be those of the
// plan's own rate (a bin's information is set by its length, not by how
// many samples it holds).
constexpr double kSamplesPerDesignBin = 120;

// The plan's stations again at its rate divided by a whole number, which
// gives each bin about kSamplesPerDesignBin samples, their allan flags off
// (which change none of the bins); `substeps` is that number, which the
// bins' kinematics take their means at (ObservationOptions: a turning
// table's means over the plan's own samples). The bins' prediction visits
// every sample: at the plan's own rate a design of 100 h spent minutes there.
// The whole number divides every station's samples, its settling's and a
// bin's at the plan's rate, so that the coarse samples start each station,
// its used part and each bin where the plan's own do.
Plan BinsPlan(const Plan& plan, double bin_s, int64_t* substeps) {
  Plan out = plan;
  out.stations.clear();
  const auto samples = [&](double s) { return std::llround(s * plan.sample_rate_hz); };
  int64_t g = std::abs(bin_s * plan.sample_rate_hz - static_cast<double>(samples(bin_s))) < 1e-9 ? samples(bin_s) : 1;
  for (const Station& st : plan.stations) g = std::gcd(std::gcd(g, st.num_samples), samples(st.settle_s));
  const int64_t wanted = static_cast<int64_t>(std::floor(plan.sample_rate_hz * bin_s / kSamplesPerDesignBin));
  *substeps = 1;
  for (int64_t k = std::min(wanted, g); k > 1; --k)
    if (g % k == 0) {
      *substeps = k;
      break;
    }
  out.sample_rate_hz = plan.sample_rate_hz / static_cast<double>(*substeps);
  for (Station st : plan.stations) {
    st.allan = false;
    out.Append(std::move(st));
  }
  return out;
}

// Plan check of a candidate plan. The noise terms depend on the longest
// Allan station alone (plan check simulates only it), so they are checked
// once per length, on a plan holding that station at the plan's rate; the
// rest of the plan is checked on its bins (BinsPlan).
class Evaluator {
 public:
  explicit Evaluator(const DesignInputs& in) : in_(in) {}
  LimitsAtPlan Evaluate(const Plan& plan) {
    const Station* longest = nullptr;
    for (const Station& st : plan.stations)
      if (st.allan && (!longest || st.duration_s > longest->duration_s)) longest = &st;
    ObservationOptions coarse = in_.observations;
    const Plan bins_plan = BinsPlan(plan, coarse.bin_s, &coarse.kinematic_substeps);
    if (!in_.triad) {
      PlanCheck check = CheckPlan(bins_plan, *in_.nominal, coarse);
      check.noise = longest ? Noise(plan, *longest, -1) : std::nullopt;
      return JudgeAtPlan(check, *in_.nominal, *in_.limits);
    }
    std::array<PlanCheck, kTriadAxes> checks;
    for (int i = 0; i < kTriadAxes; ++i) {
      checks[i] = CheckPlan(GyroPlan(bins_plan, i), in_.triad->axes[i], coarse);
      checks[i].noise = longest ? Noise(plan, *longest, i) : std::nullopt;
    }
    return JudgeAtTriadPlan(checks, *in_.triad, *in_.limits);
  }

 private:
  // The noise terms of the Allan station `st` of one gyro (axis -1) or of
  // a triad's gyro `axis`.
  std::optional<std::array<Estimate, kNoiseSize>> Noise(const Plan& plan, const Station& st, int axis) {
    const auto key = std::make_pair(axis, st.duration_s);
    const auto it = memo_.find(key);
    if (it != memo_.end()) return it->second;
    Plan alone = plan;
    alone.stations.clear();
    alone.Append(st);
    std::string station;
    return memo_[key] = axis < 0 ? PredictedNoise(alone, *in_.nominal, &station)
                                 : PredictedNoise(GyroPlan(alone, axis), in_.triad->axes[axis], &station);
  }
  const DesignInputs& in_;
  std::map<std::pair<int, double>, std::optional<std::array<Estimate, kNoiseSize>>> memo_;
};

struct State {
  std::vector<double> dwell_s;  // per block
  Plan plan;
  double total_s = 0;
  LimitsAtPlan eval;
};

bool Better(const LimitsAtPlan& a, const LimitsAtPlan& b) {
  return a.undetermined < b.undetermined || (a.undetermined == b.undetermined && a.worst < b.worst);
}

bool IsNoiseLimit(const LimitPrediction& l) { return NoiseIndexOf(GyroPart(l.limit.key)) >= 0; }

// The parameter a limit key names (a triad's key in any gyro's names), or -1.
int ParamOfLimitKey(const std::string& key) {
  const std::string rest = GyroPart(key);
  int k = ParamIndex(rest);
  for (int axis = 0; axis < kTriadAxes && k < 0; ++axis) k = SingleParamOfTriadKey(axis, rest);
  return k;
}

// The most demanding grade whose plausible ranges hold every nominal value
// and every limit's bound (docs/fit.md): a fit of the plan refuses values
// beyond its grade's, and a unit the limits pass must be fitted, not taken
// for a unit mistake (a MEMS gyro's 1000 deg/h bias is a tactical gyro's).
std::optional<Grade> GradeHolding(const std::vector<const Spec*>& gyros, const Limits& limits) {
  for (Grade g : {Grade::kTactical, Grade::kIndustrial, Grade::kConsumer}) {
    bool holds = true;
    for (const Spec* s : gyros)
      for (int k = 0; k < kNumParams; ++k)
        holds = holds && !(std::abs(s->parameters[k].value) > PlausibleAbs(k, g));
    for (const Limit& l : limits.limits) {
      const int k = ParamOfLimitKey(l.key);
      for (double bound : {l.lo, l.hi})
        if (k >= 0 && std::isfinite(bound)) holds = holds && !(std::abs(bound) > PlausibleAbs(k, g));
    }
    if (holds) return g;
  }
  return std::nullopt;
}

std::vector<const Spec*> NominalGyros(const DesignInputs& in) {
  if (!in.triad) return {in.nominal};
  return {&in.triad->axes[0], &in.triad->axes[1], &in.triad->axes[2]};
}

// A designed plan's sensor, grade and g-terms: a triad's tests its linear
// g-terms (as every triad plan does), one gyro's those of its grade.
void SetSensor(const DesignInputs& in, Plan* plan) {
  plan->grade = GradeHolding(NominalGyros(in), *in.limits).value_or(Grade::kConsumer);
  plan->sensor = in.triad ? Sensor::kTriad : Sensor::kSingle;
  plan->g_sensitivity = in.triad ? GSensitivity::kLinear : DefaultGSensitivity(plan->grade);
  plan->fit_terms = DefaultTermSettings();
  ApplyGSensitivity(plan->g_sensitivity, &plan->fit_terms);
}

class Designer {
 public:
  Designer(const DesignInputs& in, std::vector<Block> blocks) : in_(in), blocks_(std::move(blocks)), eval_(in) {
    header_ = in.base ? *in.base : Plan{};
    header_.stations.clear();
    if (!in.base) {
      SetSensor(in, &header_);
      header_.name = "designed for " + in.limits->path;
      header_.latitude_deg = in.equipment.latitude_deg.value_or(0.0);
      header_.sample_rate_hz = in.sample_rate_hz;
      header_.T_ref_C = in.nominal->T_ref_C;
      header_.settle_s = in.equipment.settle_s;
    } else if (in.equipment.latitude_deg) {
      header_.latitude_deg = *in.equipment.latitude_deg;
    }
  }

  State Make(const std::vector<double>& dwell_s) {
    State s;
    s.dwell_s = dwell_s;
    s.plan = header_;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (!(dwell_s[b] > 0)) continue;
      for (Station st : blocks_[b].stations) {
        st.duration_s = dwell_s[b] + st.settle_s;
        if (!in_.base) st.temp_C = header_.T_ref_C;  // no chamber design: all at T_ref
        s.plan.Append(st);
      }
    }
    s.total_s = PlanTime_s(s.plan, in_.equipment);
    // No station yet: every limit undetermined (a row each, so that the
    // limits keep their places), not an empty judgement.
    s.eval = s.plan.stations.empty() ? (in_.triad ? JudgeAtTriadPlan({}, *in_.triad, *in_.limits)
                                                  : JudgeAtPlan(PlanCheck{}, *in_.nominal, *in_.limits))
                                     : eval_.Evaluate(s.plan);
    excluded_.resize(s.eval.limits.size());
    Exclude(&s.eval);
    return s;
  }

  std::vector<std::string> Reasons(const Plan& plan) const {
    std::vector<std::string> out;
    for (const Station& st : plan.stations)
      for (const Block& b : blocks_)
        for (const Station& t : b.stations)
          if (t.id == st.id) out.push_back(b.reason);
    return out;
  }

  // Limits no plan of these blocks determines: out of the criterion, with why.
  void MarkUndeterminable(const State& all, const char* why) {
    for (size_t i = 0; i < all.eval.limits.size(); ++i) {
      const LimitPrediction& l = all.eval.limits[i];
      if (l.designable && !l.sigma && (!IsNoiseLimit(l) || !HasAllan())) excluded_[i] = why;
    }
  }

  bool HasAllan() const {
    return std::any_of(blocks_.begin(), blocks_.end(), [](const Block& b) { return b.allan; });
  }

  const std::vector<Block>& blocks() const { return blocks_; }

  // A plan judged as the search judges its own (the base plan's too).
  LimitsAtPlan Judged(const Plan& plan) {
    LimitsAtPlan e = eval_.Evaluate(plan);
    Exclude(&e);
    return e;
  }
  const std::string& Excluded(size_t i) const { return excluded_[i]; }
  // A judgement again under the exclusions marked since it was made.
  LimitsAtPlan WithExclusions(LimitsAtPlan e) const {
    Exclude(&e);
    return e;
  }

 private:
  void Exclude(LimitsAtPlan* e) const {
    e->undetermined = 0;
    e->worst = 0;
    for (size_t i = 0; i < e->limits.size(); ++i) {
      LimitPrediction& l = e->limits[i];
      if (!excluded_[i].empty() && l.designable) {
        l.designable = l.decided = false;
        l.why = excluded_[i];
      }
      if (l.designable && !l.sigma) ++e->undetermined;
      if (l.designable && l.sigma) e->worst = std::max(e->worst, l.ratio);
    }
  }

  const DesignInputs& in_;
  std::vector<Block> blocks_;
  Evaluator eval_;
  Plan header_;
  std::vector<std::string> excluded_;
};

double Lengthened_s(double dwell_s) { return std::max(dwell_s + 60, 60 * std::ceil(dwell_s * 1.25 / 60)); }

int ParamUndetermined(const LimitsAtPlan& e) {
  return static_cast<int>(std::count_if(e.limits.begin(), e.limits.end(), [](const LimitPrediction& l) {
    return l.designable && !l.sigma && !IsNoiseLimit(l);
  }));
}

bool AllDecided(const LimitsAtPlan& e) {
  return std::all_of(e.limits.begin(), e.limits.end(),
                     [](const LimitPrediction& l) { return !l.designable || l.decided; });
}

// Whether only the Allan station can help: a noise limit undetermined, or
// the worst one (a noise term's sigma depends on that station alone).
bool WorstIsNoise(const LimitsAtPlan& e) {
  const LimitPrediction* worst = nullptr;
  for (const LimitPrediction& l : e.limits) {
    if (!l.designable) continue;
    if (!l.sigma && IsNoiseLimit(l)) return true;
    if (l.sigma && (!worst || l.ratio > worst->ratio)) worst = &l;
  }
  return worst && IsNoiseLimit(*worst);
}

double SumOfRatios(const LimitsAtPlan& e) {
  double sum = 0;
  for (const LimitPrediction& l : e.limits)
    if (l.designable && l.sigma) sum += l.ratio;
  return sum;
}

// First the blocks that determine the limited parameters: the one that
// determines most (then the shortest) at a time, while one helps.
State DetermineFirst(Designer& d, State s) {
  while (ParamUndetermined(s.eval) > 0) {
    std::optional<State> best;
    for (size_t b = 0; b < d.blocks().size(); ++b) {
      if (s.dwell_s[b] > 0) continue;
      std::vector<double> dwell = s.dwell_s;
      dwell[b] = d.blocks()[b].start_dwell_s;
      State t = d.Make(dwell);
      const int u = ParamUndetermined(t.eval);
      if (!best || u < ParamUndetermined(best->eval) || (u == ParamUndetermined(best->eval) && t.total_s < best->total_s))
        best = std::move(t);
    }
    if (!best || ParamUndetermined(best->eval) >= ParamUndetermined(s.eval)) break;
    s = std::move(*best);
  }
  return s;
}

// One greedy step: of lengthening each block of the plan (by a quarter, at
// least a minute) or adding one, the move that lowers the worst ratio most
// per second it costs (fewer undetermined limits first; the sum of ratios
// breaks a tie at the worst). Only the Allan station when the worst is a
// noise term. None when no move helps.
std::optional<State> Step(Designer& d, const State& s) {
  const bool noise_only = WorstIsNoise(s.eval);
  std::optional<State> best, forced;
  double best_score = 0, best_sum_score = 0;
  std::optional<State> best_sum;
  for (size_t b = 0; b < d.blocks().size(); ++b) {
    if (noise_only && !d.blocks()[b].allan) continue;
    std::vector<double> dwell = s.dwell_s;
    dwell[b] = dwell[b] > 0 ? Lengthened_s(dwell[b]) : d.blocks()[b].start_dwell_s;
    State t = d.Make(dwell);
    const double dt = std::max(t.total_s - s.total_s, 1.0);
    if (t.eval.undetermined > s.eval.undetermined) continue;
    const double score = t.eval.undetermined < s.eval.undetermined
                             ? 1e12 * (s.eval.undetermined - t.eval.undetermined) / dt
                             : (s.eval.worst - t.eval.worst) / dt;
    const double sum_score = (SumOfRatios(s.eval) - SumOfRatios(t.eval)) / dt;
    if (noise_only && !forced) forced = t;
    if (score > best_score) best_score = score, best = t;
    if (sum_score > best_sum_score) best_sum_score = sum_score, best_sum = std::move(t);
  }
  if (best) return best;
  if (noise_only && forced && s.eval.undetermined > 0) return forced;  // towards the tau B shows at
  return best_sum;
}

std::vector<State> Trajectory(Designer& d, State s, double budget_s, double max_s) {
  std::vector<State> path{std::move(s)};
  for (int step = 0; step < 400; ++step) {
    const State& cur = path.back();
    if (cur.total_s >= budget_s && (AllDecided(cur.eval) || cur.total_s >= max_s)) break;
    std::optional<State> next = Step(d, cur);
    if (!next) break;
    path.push_back(std::move(*next));
  }
  return path;
}

std::vector<bool> DecidedSet(const LimitsAtPlan& e) {
  std::vector<bool> out;
  for (const LimitPrediction& l : e.limits) out.push_back(l.decided);
  return out;
}

// Whether every limit newly decided at `b` (against `a`) is decided at `m`.
bool DecidesTheNew(const LimitsAtPlan& a, const LimitsAtPlan& b, const LimitsAtPlan& m) {
  for (size_t i = 0; i < b.limits.size(); ++i)
    if (b.limits[i].decided && !a.limits[i].decided && !m.limits[i].decided) return false;
  return true;
}

// The refusal of a budget below the smallest plan the search reaches.
std::string BudgetTooShortText(double budget_s, double smallest_s) {
  char what[200];
  std::snprintf(what, sizeof what, "the budget %g h is shorter than the smallest plan that determines the limits (%g h)",
                budget_s / 3600, smallest_s / 3600);
  return what;
}

// A block's dwell half way from lo to hi, to the minute, never outside
// [lo, hi]: a block the step left alone keeps its dwell (a base plan's 20 s
// is neither rounded away nor up).
double MidDwell_s(double lo_s, double hi_s) {
  if (lo_s == hi_s) return lo_s;
  return std::clamp(60 * std::round((lo_s + hi_s) / 120), std::min(lo_s, hi_s), std::max(lo_s, hi_s));
}

// A greedy step is a quarter of a block's length: where one decides a
// limit the others before it did not, bisection between the two (the
// blocks of both, to the minute) finds the shortest plan that decides it,
// which joins the path.
std::vector<State> Refined(Designer& d, const std::vector<State>& path) {
  std::vector<State> out{path.front()};
  std::vector<bool> seen = DecidedSet(path.front().eval);
  for (size_t i = 1; i < path.size(); ++i) {
    const std::vector<bool> now = DecidedSet(path[i].eval);
    bool is_new = false;
    for (size_t k = 0; k < now.size(); ++k) is_new = is_new || (now[k] && !seen[k]);
    if (is_new) {
      State lo = path[i - 1], hi = path[i];
      for (int it = 0; it < 12 && hi.total_s - lo.total_s > 60; ++it) {
        std::vector<double> mid = hi.dwell_s;
        for (size_t b = 0; b < mid.size(); ++b)
          if (lo.dwell_s[b] > 0) mid[b] = MidDwell_s(lo.dwell_s[b], hi.dwell_s[b]);
        if (mid == lo.dwell_s || mid == hi.dwell_s) break;
        State m = d.Make(mid);
        (DecidesTheNew(path[i - 1].eval, path[i].eval, m.eval) ? hi : lo) = std::move(m);
      }
      if (hi.dwell_s != path[i].dwell_s) out.push_back(std::move(hi));
    }
    for (size_t k = 0; k < now.size(); ++k) seen[k] = seen[k] || now[k];
    out.push_back(path[i]);
  }
  return out;
}

// The time left under the budget, given to the block it helps most (kept
// only when it does not make the plan worse).
State Fill(Designer& d, State s, double budget_s) {
  const State base = s;
  for (size_t b = 0; b < d.blocks().size(); ++b) {
    const double n = static_cast<double>(d.blocks()[b].stations.size());
    const double add = std::floor((budget_s - base.total_s) / n);
    if (!(base.dwell_s[b] > 0) || add < 1) continue;
    std::vector<double> dwell = base.dwell_s;
    dwell[b] += add;
    State t = d.Make(dwell);
    if (t.total_s <= budget_s && !Better(s.eval, t.eval)) s = std::move(t);
  }
  return s;
}

std::vector<Block> CandidateBlocks(const DesignInputs& in) {
  std::vector<Block> out;
  if (in.triad) {
    AddTriadBlocks(in.equipment, AnyNoiseLimit(*in.limits) || CorrelatedNoise(NominalGyros(in)), &out);
    return out;
  }
  AddRatePairs(in.equipment, &out);
  // Always candidates: a misalignment the plan cannot see is held, and its
  // share (docs/fit.md, held terms) weighs on eps_K and the bias too.
  AddMisalignmentPairs(in.equipment, &out);
  AddStaticPair(in.equipment, &out);
  if (AnyNoiseLimit(*in.limits) || CorrelatedNoise(NominalGyros(in))) out.push_back(AllanBlock(in.equipment));
  return out;
}

constexpr double kMinSamplesPerBin = 10;

void CheckInputs(const DesignInputs& in) {
  if (!in.nominal || !in.limits) throw Error("plan design: a nominal spec and limits are needed");
  // A limit naming no quantity of the sensor (one gyro's key for a triad,
  // a triad's for one gyro) is refused by the judgement's own message.
  if (in.triad) JudgeTriad(*in.triad, *in.limits);
  else Judge(*in.nominal, *in.limits);
  const std::vector<const Spec*> gyros = NominalGyros(in);
  for (size_t i = 0; i < gyros.size(); ++i)
    RequireNoise(*gyros[i], in.nominal_path.empty() ? "the nominal" : in.nominal_path, in.triad ? int(i) : -1);
  if (!(in.budget_s > 0)) throw Error("plan design: the budget must be positive");
  // A bin of fewer samples has no scatter of its own to weigh it by, and a
  // station of minutes may hold none: refused, not designed on.
  const double rate_hz = in.base ? in.base->sample_rate_hz : in.sample_rate_hz;
  if (!(rate_hz * in.observations.bin_s >= kMinSamplesPerBin))
    throw Error("plan design: " + MessageNumber(rate_hz) + " Hz gives under " + MessageNumber(kMinSamplesPerBin) +
                " samples a " + MessageNumber(in.observations.bin_s) + " s bin" +
                (in.base ? " (the base plan's rate)" : "") +
                ": raise the sample rate (--sample-rate-hz) or the bin (--bin-s)");
  if (!in.equipment.positions.empty() && !in.base && !in.equipment.AllowsPosition("up") &&
      !(in.equipment.AllowsPosition("down")))
    throw Error(in.equipment.path, 0,
                std::string("plan design needs ") + (in.triad ? "the unit's axes" : "IRA") +
                    " up (or down) among the table's positions");
  if (!in.base) return;
  if ((in.base->sensor == Sensor::kTriad) != (in.triad != nullptr))
    throw Error(in.base->path, 0,
                std::string("plan design: the base plan is ") + (in.triad ? "one gyro's" : "a triad's") +
                    ", and the nominal and limits are " + (in.triad ? "a triad's" : "one gyro's"));
  if (in.base->equipment.Any())
    throw Error(in.base->path, 0, "plan design: a base plan with an 'equipment' key is not designed yet");
}

// No station helps decide any limit: a plan of none would be written (and
// refused by every command that reads it). Each limit with its reason.
std::string NoPlanText(const LimitsAtPlan& rows, const std::vector<std::string>& why) {
  std::string text = "plan design: no station helps decide any of the limits, so no plan is written:";
  for (size_t i = 0; i < rows.limits.size(); ++i) text += (i ? "; " : " ") + rows.limits[i].limit.key + ": " + why[i];
  return text;
}

// Each row's needs_s (the first plan of the path that decides it) and, for
// a row none decides, why; needs_all_s.
void PutNeeds(const Designer& d, const std::vector<State>& path, double max_s, PlanDesign* out) {
  const size_t nl = path.front().eval.limits.size();
  out->needs_s.assign(nl, std::nullopt);
  out->needs_why.assign(nl, "");
  for (const State& s : path) {
    for (size_t i = 0; i < nl; ++i)
      if (!out->needs_s[i] && s.eval.limits[i].decided) out->needs_s[i] = s.total_s;
    if (!out->needs_all_s && AllDecided(s.eval)) out->needs_all_s = s.total_s;
  }
  char cap[160];
  std::snprintf(cap, sizeof cap, "not decided by any plan the design reaches within %g h", max_s / 3600);
  for (size_t i = 0; i < nl; ++i)
    if (!out->needs_s[i])  // a row no plan can decide says why (the nominal on its bound, held, a figure)
      out->needs_why[i] = !d.Excluded(i).empty()              ? d.Excluded(i)
                          : !path.front().eval.limits[i].designable ? path.front().eval.limits[i].why
                                                                   : cap;
}

// What the plan written needs said beside it.
void AddDesignNotes(const DesignInputs& in, PlanDesign* out) {
  const double samples = static_cast<double>(out->plan.TotalSamples());
  if (samples > kDefaultMaxSamples) {
    char note[240];
    std::snprintf(note, sizeof note,
                  "the plan holds %.3g samples, more than the %.3g that plan check, simulate and fit take unless "
                  "given --max-samples %.3g (or a lower --sample-rate-hz)",
                  samples, kDefaultMaxSamples, std::ceil(samples / 1e8) * 1e8);
    out->notes.push_back(note);
  }
  if (!in.base && !in.equipment.latitude_deg)
    out->notes.push_back("site.latitude_deg is 0: no equipment file gave the lab's; set it in the plan before the "
                         "test (the fit takes the Earth rate from it)");
  if (!in.base && !GradeHolding(NominalGyros(in), *in.limits))
    out->notes.push_back("a limit's bound or a nominal value lies beyond even a consumer gyro's plausible range: the "
                         "fit of this plan refuses a unit beyond that range as a unit or sign mistake, though the "
                         "limits would pass it");
  if (in.equipment.chamber)
    out->notes.push_back("the chamber is read, but temperatures, soak and ramp are not designed yet");
  if (in.equipment.axes > 1) out->notes.push_back("the design turns the table about its vertical axis only");
}

}  // namespace

PlanDesign DesignPlan(const DesignInputs& in) {
  CheckInputs(in);
  Designer d(in, in.base ? BaseBlocks(*in.base) : CandidateBlocks(in));
  const size_t nb = d.blocks().size();
  std::vector<double> start(nb, 0.0), every(nb, 0.0);
  for (size_t b = 0; b < nb; ++b) {
    every[b] = d.blocks()[b].start_dwell_s;
    const TriadStart t = d.blocks()[b].triad_start;
    if (in.base || d.blocks()[b].allan || t == TriadStart::kAlways ||
        (t == TriadStart::kForSeveralGyros && NeedsEveryAxis(*in.limits)))
      start[b] = every[b];
  }
  const State all = d.Make(every);
  d.MarkUndeterminable(all, in.base ? "the base plan's stations do not determine it"
                                    : "no station the design may choose determines it (its stations: "
                                      "the table's rates and still positions at the site's temperature, "
                                      "within the equipment where given; a chamber's temperatures are not "
                                      "designed yet)");
  // No limit a plan could decide: no plan, whatever the Allan station the
  // nominal's noise asks for beside the others.
  const LimitsAtPlan judged = d.WithExclusions(all.eval);
  if (std::none_of(judged.limits.begin(), judged.limits.end(),
                   [](const LimitPrediction& l) { return l.designable; })) {
    std::vector<std::string> why;
    for (const LimitPrediction& l : judged.limits) why.push_back(l.why);
    throw Error(in.limits->path, 0, NoPlanText(judged, why));
  }
  State first = in.base ? d.Make(start) : DetermineFirst(d, d.Make(start));
  // Every plan the search reaches is at least as long as the first (its
  // steps and their bisections only lengthen blocks): a budget below it is
  // refused before the search.
  if (first.total_s > in.budget_s + 1e-6) throw Error(BudgetTooShortText(in.budget_s, first.total_s));
  const std::vector<State> path = Refined(d, Trajectory(d, std::move(first), in.budget_s, in.max_s));
  PlanDesign out;
  PutNeeds(d, path, in.max_s, &out);
  const State* at = nullptr;
  for (const State& s : path)
    if (s.total_s <= in.budget_s + 1e-6) at = &s;  // a budget given as a needs_h, back from hours
  if (!at) throw Error(BudgetTooShortText(in.budget_s, path.front().total_s));
  const State final_state = Fill(d, *at, in.budget_s);
  if (final_state.plan.stations.empty()) throw Error(in.limits->path, 0, NoPlanText(final_state.eval, out.needs_why));
  out.plan = final_state.plan;
  out.reasons = d.Reasons(out.plan);
  out.total_s = final_state.total_s;
  out.at_budget = final_state.eval;
  if (in.base) {
    out.base = d.Judged(*in.base);
    out.base_total_s = PlanTime_s(*in.base, in.equipment);
  }
  AddDesignNotes(in, &out);
  return out;
}

}  // namespace gyrocal
