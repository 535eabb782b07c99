#include "calib/accept.h"

#include <cmath>
#include <cstdio>

#include "calib/error.h"
#include "calib/number.h"
#include "calib/yaml_util.h"

namespace gyrocal {

namespace {

// The unit of a parameter or noise key.
const char* UnitOf(const std::string& key) {
  const int p = ParamIndex(key);
  if (p >= 0) return kParams[p].unit;
  const int n = NoiseIndexOf(key);
  return n >= 0 ? kNoise[n].unit : "";
}

const Estimate* Find(const Spec& spec, const std::string& key) {
  const int p = ParamIndex(key);
  if (p >= 0) return &spec.parameters[p];
  const int n = NoiseIndexOf(key);
  return n >= 0 ? &spec.noise[n] : nullptr;
}

}  // namespace

Limits ReadLimits(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  CheckVersion(root, "gyrocal_limits", kLimitsMajorVersion, path);
  CheckKeys(root, {"gyrocal_limits", "name", "limits", "decision"}, "limits file", path);
  Limits out;
  out.path = path;
  if (const YAML::Node d = root["decision"]) {
    RequireMap(d, "'decision'", path);
    CheckKeys(d, {"coverage_k"}, "'decision'", path);
    if (d["coverage_k"]) {
      out.coverage_k = ReadNumber(d["coverage_k"], "'decision.coverage_k'", path);
      if (out.coverage_k < 0) throw Error(path, LineOf(d["coverage_k"]), "'decision.coverage_k' is negative");
    }
  }
  const YAML::Node l = root["limits"];
  if (!l || !l.IsMap() || l.size() == 0) throw Error(path, LineOf(l), "'limits' must be a non-empty map");
  for (const auto& kv : l) {
    Limit lim;
    lim.key = kv.first.Scalar();
    lim.line = LineOf(kv.first);
    if (ParamIndex(lim.key) < 0 && NoiseIndexOf(lim.key) < 0)
      throw Error(path, lim.line, "unknown key '" + lim.key + "': not a parameter or noise term of a spec");
    const YAML::Node b = kv.second;
    const std::string what = "limit on '" + lim.key + "'";
    RequireMap(b, what, path);
    CheckKeys(b, {"max_abs", "max", "min", "range"}, what, path);
    const bool abs = bool(b["max_abs"]), range = bool(b["range"]), lo = bool(b["min"]), hi = bool(b["max"]);
    if ((abs && (range || lo || hi)) || (range && (lo || hi)) || !(abs || range || lo || hi))
      throw Error(path, lim.line, what + ": give max_abs, or range, or min and/or max");
    if (abs) {
      const double a = ReadNumber(b["max_abs"], what + " max_abs", path);
      if (a < 0) throw Error(path, LineOf(b["max_abs"]), what + ": max_abs is negative");
      lim.lo = -a;
      lim.hi = a;
      lim.text = "|x| <= " + FormatDouble(a);
    } else if (range) {
      const YAML::Node r = b["range"];
      if (!r.IsSequence() || r.size() != 2) throw Error(path, LineOf(r), what + ": range must be [lo, hi]");
      lim.lo = ReadNumber(r[0], what + " range", path);
      lim.hi = ReadNumber(r[1], what + " range", path);
      lim.text = FormatDouble(lim.lo) + " <= x <= " + FormatDouble(lim.hi);
    } else {
      if (lo) lim.lo = ReadNumber(b["min"], what + " min", path);
      if (hi) lim.hi = ReadNumber(b["max"], what + " max", path);
      lim.text = lo && hi ? FormatDouble(lim.lo) + " <= x <= " + FormatDouble(lim.hi)
                 : lo     ? "x >= " + FormatDouble(lim.lo)
                          : "x <= " + FormatDouble(lim.hi);
    }
    if (!(lim.lo <= lim.hi)) throw Error(path, lim.line, what + ": the interval is empty");
    out.limits.push_back(lim);
  }
  return out;
}

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "PASS";
    case Verdict::kFail: return "FAIL";
    case Verdict::kInconclusive: return "INCONCLUSIVE";
  }
  return "?";
}

int ExitCodeOf(Verdict v) { return v == Verdict::kPass ? 0 : v == Verdict::kFail ? 1 : 3; }

Acceptance Judge(const Spec& spec, const Limits& limits) {
  Acceptance a;
  bool any_fail = false, any_inconclusive = false;
  for (const Limit& lim : limits.limits) {
    const Estimate* e = Find(spec, lim.key);
    if (!e || e->undetermined)
      throw Error(limits.path, lim.line,
                  "limit on '" + lim.key + "', which the spec does not hold (undetermined): no verdict can be given");
    LimitResult r;
    r.limit = lim;
    r.value = e->value;
    r.sigma = e->sigma;
    r.margin = std::min(r.value - lim.lo, lim.hi - r.value);
    const double k = limits.coverage_k;
    if (r.sigma && *r.sigma > 0) r.margin_sigmas = r.margin / *r.sigma;
    if (r.value < lim.lo || r.value > lim.hi) {
      r.verdict = Verdict::kFail;
    } else if (!r.sigma || (r.value - k * *r.sigma >= lim.lo && r.value + k * *r.sigma <= lim.hi)) {
      r.verdict = Verdict::kPass;
    } else {
      r.verdict = Verdict::kInconclusive;
    }
    any_fail = any_fail || r.verdict == Verdict::kFail;
    any_inconclusive = any_inconclusive || r.verdict == Verdict::kInconclusive;
    a.results.push_back(r);
  }
  a.overall = any_fail ? Verdict::kFail : any_inconclusive ? Verdict::kInconclusive : Verdict::kPass;
  return a;
}

std::string AcceptanceReport(const Spec& spec, const std::string& spec_path, const Limits& limits,
                             const Acceptance& acc) {
  std::string md;
  char buf[512];
  md += "# Acceptance test: " + (spec.gyro_model.empty() ? std::string("gyro") : spec.gyro_model) +
        (spec.gyro_serial.empty() ? "" : " " + spec.gyro_serial) + "\n\n";
  md += std::string("**Overall verdict: ") + VerdictName(acc.overall) + "**\n\n";
  md += "Spec: `" + spec_path + "`. Limits: `" + limits.path + "`.\n\n";
  std::snprintf(buf, sizeof buf,
                "Decision rule: PASS when the whole interval value +/- %g sigma lies inside the limit; FAIL when the "
                "value itself lies outside; INCONCLUSIVE otherwise (the interval straddles the limit). A value without "
                "a sigma is judged on the value alone.\n\n",
                limits.coverage_k);
  md += buf;
  md += "| parameter | limit | value | 1-sigma | margin | margin / sigma | verdict |\n";
  md += "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : acc.results) {
    const std::string unit = UnitOf(r.limit.key);
    std::string text = r.limit.text;  // a '|' would end the Markdown cell
    for (size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) text.replace(at, 1, "\\|");
    char sigma[32] = "none";
    if (r.sigma) std::snprintf(sigma, sizeof sigma, "%.4g", *r.sigma);
    std::snprintf(buf, sizeof buf, "| `%s` | %s %s | %.6g | %s | %.4g %s | %s | %s%s |\n", r.limit.key.c_str(),
                  text.c_str(), unit.c_str(), r.value, sigma,
                  r.margin, unit.c_str(), r.margin_sigmas ? FormatDouble(std::round(*r.margin_sigmas * 100) / 100).c_str() : "-",
                  VerdictName(r.verdict), r.sigma ? "" : " (no sigma: judged on the value)");
    md += buf;
  }
  md += "\n## Provenance of the spec\n\n";
  const std::vector<ProvenanceEntry> prov = ProvenanceEntries(spec);
  for (const auto& e : prov)
    md += e.is_data ? "- data: `" + e.file + "` (SHA-256 " + e.sha256 + ", " + std::to_string(e.rows) + " rows)\n"
                    : "- " + e.key + ": " + e.text + "\n";
  if (prov.empty()) md += "- the spec records no provenance (a nominal or hand-written spec)\n";
  return md;
}

}  // namespace gyrocal
