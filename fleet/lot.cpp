#include "fleet/lot.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <thread>

#include "calib/error.h"
#include "calib/parallel.h"
#include "gyrocal/version.h"
#include "calib/triad.h"
#include "io/spec_io.h"
#include "io/triad_spec_io.h"

namespace gyrocal::fleet {

namespace {

// A registered spec's bytes in a private temporary file, for the readers
// of io/, which read paths; removed when done.
class SpecScratch {
 public:
  explicit SpecScratch(const std::string& bytes) {
    const char* tmp = std::getenv("TMPDIR");
    path_ = std::string(tmp && *tmp ? tmp : "/tmp") + "/gyrocal-fleet-XXXXXX";
    const int fd = ::mkstemp(path_.data());
    if (fd < 0) throw Error(path_, 0, "cannot make a temporary file for a registered spec");
    const bool ok = ::write(fd, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size());
    ::close(fd);
    if (!ok) {
      ::unlink(path_.c_str());
      throw Error(path_, 0, "cannot write a registered spec to a temporary file");
    }
  }
  ~SpecScratch() { ::unlink(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A registered spec judged: a gyro's read in memory (its version was
// checked when it was added), a triad's or an IMU's through a scratch file.
Acceptance JudgeBytes(const std::string& bytes, const std::string& sensor, const Limits& limits,
                      const std::string& serial) {
  try {
    if (sensor == "gyro") return Judge(SpecFromYaml(YAML::Load(bytes), "registered spec of " + serial), limits);
    SpecScratch scratch(bytes);
    return JudgeTriad(ReadTriadSpec(scratch.path()), limits);
  } catch (const Error& e) {
    // The limits' own problem names its line; with the unit, since one kind's
    // key refused for another (a triad's against a gyro) is about both.
    if (e.file() == limits.path)
      throw Error(e.file(), e.line(), e.problem() + " (unit " + QuotedField(serial) + ", sensor " + sensor + ")");
    throw Error("the registered spec of unit " + QuotedField(serial) + ": " + e.problem());
  } catch (const YAML::Exception& e) {
    throw Error("the registered spec of unit " + QuotedField(serial) + ": " + e.what());
  }
}

// Each calibration's acceptance: recorded by this version against these
// limits, or judged on all cores a chunk at a time (the database read in
// order, the specs parsed in parallel). fresh[k]: judged now.
std::vector<Acceptance> JudgeAll(const Registry& registry, const std::vector<CalibrationRow>& all,
                                 const Limits& limits, const std::string& limits_sha256, std::vector<bool>* fresh) {
  constexpr size_t kChunk = 256;
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::map<int64_t, Acceptance> recorded = registry.RecordedAcceptances(limits_sha256, GYROCAL_VERSION);
  std::vector<Acceptance> out(all.size());
  std::vector<CalibrationRow> rows;
  std::vector<size_t> where;
  fresh->assign(all.size(), false);
  for (size_t k = 0; k < all.size(); ++k) {
    if (const auto it = recorded.find(all[k].id); it != recorded.end()) {
      out[k] = it->second;
      continue;
    }
    rows.push_back(all[k]);
    where.push_back(k);
    (*fresh)[k] = true;
  }
  for (size_t start = 0; start < rows.size(); start += kChunk) {
    const size_t n = std::min(kChunk, rows.size() - start);
    std::vector<std::string> bytes(n);
    for (size_t i = 0; i < n; ++i) bytes[i] = registry.SpecBytes(rows[start + i].id);
    std::vector<std::string> errors(n);
    RunTasks(n, threads, [&](size_t i) {
      const CalibrationRow& c = rows[start + i];
      try {
        out[where[start + i]] = JudgeBytes(bytes[i], c.sensor, limits, c.serial);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    });
    for (size_t i = 0; i < n; ++i)
      if (!errors[i].empty()) throw Error(errors[i]);  // the first unit's in order, whatever the threads did
  }
  return out;
}

Verdict Worst(Verdict a, Verdict b) {
  if (a == Verdict::kFail || b == Verdict::kFail) return Verdict::kFail;
  if (a == Verdict::kInconclusive || b == Verdict::kInconclusive) return Verdict::kInconclusive;
  return Verdict::kPass;
}

// The quantity's value in a unit's parameters (measured: value or
// not_significant), else from the judged result (a figure such as
// nonlinearity_ppm); none when not measured.
std::optional<double> MeasuredValue(const std::vector<ParameterRow>& params, const LimitResult& r, std::string* unit) {
  for (const ParameterRow& p : params) {
    if (p.name != r.limit.key) continue;
    *unit = p.unit;
    if (Measured(p)) return p.value;
    return std::nullopt;
  }
  if (r.determined) return r.value;
  return std::nullopt;
}

struct Column {
  LotParameter out;
  std::vector<double> values;
  std::vector<std::string> serials;
};

void AddUnitResults(const LotUnit& unit, const Acceptance& a, const std::vector<ParameterRow>& params,
                    std::vector<Column>* columns, std::map<std::string, size_t>* index) {
  for (const LimitResult& r : a.results) {
    auto [it, fresh] = index->try_emplace(r.limit.key, columns->size());
    if (fresh) {
      columns->push_back({});
      LotParameter& p = columns->back().out;
      p.name = r.limit.key, p.limit_text = r.limit.text, p.lo = r.limit.lo, p.hi = r.limit.hi;
    }
    Column& c = (*columns)[it->second];
    if (r.verdict == Verdict::kFail) c.out.outside.push_back(unit.serial);
    if (r.verdict == Verdict::kInconclusive) c.out.inconclusive.push_back(unit.serial);
    if (const auto v = MeasuredValue(params, r, &c.out.unit)) {
      c.values.push_back(*v);
      c.serials.push_back(unit.serial);
    } else {
      c.out.not_measured.push_back(unit.serial);
    }
  }
}

// The variables plan on one quantity: Q against k on each finite side.
void ApplyVariablesPlan(const LotRuleOptions& o, LotParameter* p) {
  const Capability& c = p->capability;
  p->plan_k = VariablesPlanK(c.n, o.aql, o.producer_risk);
  if (!p->plan_k) {
    p->plan_verdict = Verdict::kInconclusive;
    p->plan_reason = "fewer than 3 units measured it";
    return;
  }
  // sd 0 (every unit equal) gives no Q: a plan by the spread has no spread
  // to judge. Every unit beyond a limit is still a FAIL.
  if (!(c.sd > 0)) {
    const bool beyond = c.mean > p->hi || c.mean < p->lo;
    p->plan_verdict = beyond ? Verdict::kFail : Verdict::kInconclusive;
    p->plan_reason = beyond ? "sd 0: every unit equal, beyond a limit"
                            : "sd 0: every unit equal; a variables plan needs sd > 0";
    return;
  }
  const double sd = c.sd;
  if (std::isfinite(p->hi)) p->q_upper = (p->hi - c.mean) / sd;
  if (std::isfinite(p->lo)) p->q_lower = (c.mean - p->lo) / sd;
  const bool short_u = p->q_upper && *p->q_upper < *p->plan_k, short_l = p->q_lower && *p->q_lower < *p->plan_k;
  p->plan_verdict = short_u || short_l ? Verdict::kFail : Verdict::kPass;
}

std::string RuleText(const Limits& limits, const LotRuleOptions& o) {
  const std::string units = std::string("each unit's latest calibration judged against the limits (") +
                            DecisionRuleName(limits.rule) + ", k = " + MessageNumber(limits.coverage_k) + ")";
  if (o.rule == LotRule::kEveryUnit)
    return "every unit PASS: " + units + "; the lot PASSes when every unit PASSes, FAILs when any FAILs, else INCONCLUSIVE";
  return "variables plan in the manner of ANSI/ASQ Z1.9 (sd method, AQL " + MessageNumber(100 * o.aql) +
         "%, producer's risk " + MessageNumber(100 * o.producer_risk) +
         "%, k by Wallis's approximation for each quantity's n): a quantity is accepted when (USL - mean)/sd and "
         "(mean - LSL)/sd are at least k; the lot PASSes when every quantity is accepted, FAILs when one is not, "
         "INCONCLUSIVE when one has fewer than 3 units; " + units + " for the record";
}

}  // namespace

LotReport EvaluateLot(Registry* registry, const std::string& lot, const Limits& limits, const LotRuleOptions& rule,
                      const std::string& limits_sha256, const std::string& now_utc) {
  LotReport rep;
  rep.lot = lot;
  rep.options = rule;
  rep.rule = RuleText(limits, rule);
  // The lot read in one read transaction: one lock for its thousands of
  // reads (it was one a query), and one view of it.
  std::optional<Registry::Snapshot> snapshot(std::in_place, *registry);
  const std::vector<CalibrationRow> latest = registry->LatestOfLot(lot);
  if (latest.empty()) throw Error("lot " + QuotedField(lot) + " has no calibrations in the registry");
  std::vector<Column> columns;
  std::map<std::string, size_t> index;
  std::vector<bool> fresh;
  const std::vector<Acceptance> judged = JudgeAll(*registry, latest, limits, limits_sha256, &fresh);
  for (size_t k = 0; k < latest.size(); ++k) {
    const CalibrationRow& c = latest[k];
    const Acceptance& a = judged[k];
    LotUnit u{c.serial, c.test_date, c.id, Verdict::kPass, ""};
    u.verdict = a.overall;
    u.reason = a.overall_reason;
    rep.verdict = Worst(rep.verdict, u.verdict);
    AddUnitResults(u, a, registry->Parameters(c.id), &columns, &index);
    rep.units.push_back(u);
  }
  rep.n = static_cast<int>(rep.units.size());
  Verdict plan = Verdict::kPass;
  for (Column& c : columns) {
    c.out.capability = CapabilityOf(c.values, c.out.lo, c.out.hi);
    for (size_t i : Outliers(c.values)) c.out.outliers.push_back(c.serials[i]);
    ApplyVariablesPlan(rule, &c.out);
    plan = Worst(plan, c.out.plan_verdict);
    rep.parameters.push_back(std::move(c.out));
  }
  if (rule.rule == LotRule::kVariables) rep.verdict = plan;
  snapshot.reset();  // before the write transaction
  // Recorded once every unit is judged: limits that fail halfway record nothing.
  std::vector<Registry::AcceptanceRecord> records;
  for (size_t k = 0; k < latest.size(); ++k)
    if (fresh[k])
      records.push_back({latest[k].id, limits_sha256, DecisionRuleName(limits.rule), limits.coverage_k, judged[k],
                         now_utc, GYROCAL_VERSION});
  registry->RecordAcceptances(records);
  return rep;
}

namespace {

nlohmann::ordered_json Optional(const std::optional<double>& x) {
  return x ? nlohmann::ordered_json(*x) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json Bound(double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr; }

}  // namespace

nlohmann::ordered_json LotToJson(const LotReport& rep) {
  nlohmann::ordered_json j;
  j["lot"] = rep.lot;
  j["n"] = rep.n;
  j["verdict"] = VerdictName(rep.verdict);
  j["rule"] = rep.rule;
  if (rep.options.rule == LotRule::kVariables)
    j["plan"] = {{"kind", "variables"}, {"aql", rep.options.aql}, {"producer_risk", rep.options.producer_risk},
                 {"k_method", "Wallis: Phi((z_AQL - k) / sqrt(1/n + k^2/(2n))) = 1 - producer_risk"}};
  j["cpk_interval"] = "Bissell (1990): Cpk +/- 1.96 sqrt(1/(9n) + Cpk^2/(2(n-1)))";
  j["outlier_rule"] = "more than 4 sd from the mean of the other units (leave-one-out)";
  j["parameters"] = nlohmann::ordered_json::array();
  for (const LotParameter& p : rep.parameters) {
    const Capability& c = p.capability;
    nlohmann::ordered_json e;
    e["name"] = p.name;
    e["unit"] = p.unit;
    e["limit"] = p.limit_text;
    e["lsl"] = Bound(p.lo);
    e["usl"] = Bound(p.hi);
    e["n"] = c.n;
    e["mean"] = c.n > 0 ? nlohmann::ordered_json(c.mean) : nullptr;
    e["sd"] = c.n > 1 ? nlohmann::ordered_json(c.sd) : nullptr;
    e["cp"] = Optional(c.cp);
    e["cpk"] = Optional(c.cpk);
    e["cpk_ci95"] = c.cpk_ci95 ? nlohmann::ordered_json{(*c.cpk_ci95)[0], (*c.cpk_ci95)[1]} : nullptr;
    e["outside"] = p.outside;
    e["inconclusive"] = p.inconclusive;
    e["outliers"] = p.outliers;
    e["not_measured"] = p.not_measured;
    if (rep.options.rule == LotRule::kVariables) {
      const auto index = [](const std::optional<double>& q) {
        return q && std::isfinite(*q) ? nlohmann::ordered_json(*q) : nlohmann::ordered_json(nullptr);
      };
      e["k"] = Optional(p.plan_k);
      e["q_upper"] = index(p.q_upper);
      e["q_lower"] = index(p.q_lower);
      e["plan_verdict"] = VerdictName(p.plan_verdict);
      if (!p.plan_reason.empty()) e["plan_reason"] = p.plan_reason;
    }
    j["parameters"].push_back(e);
  }
  j["units"] = nlohmann::ordered_json::array();
  for (const LotUnit& u : rep.units) {
    nlohmann::ordered_json row = {{"serial", u.serial}, {"test_date", u.test_date}, {"calibration", u.calibration_id},
                                  {"verdict", VerdictName(u.verdict)}};
    if (!u.reason.empty()) row["reason"] = u.reason;
    j["units"].push_back(row);
  }
  return j;
}

}  // namespace gyrocal::fleet
