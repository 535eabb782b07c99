#include "report/acceptance_report.h"

#include <cmath>
#include <cstdio>

#include "calib/units.h"
#include "io/number.h"
#include "io/spec_io.h"
#include "report/escape.h"
#include "report/rounding.h"

namespace gyrocal {

namespace {

std::string UnitOf(const std::string& key) {
  const char* u = FigureKeyUnit(key);
  return u ? u : UnitOfKey(key);
}

// The value and 1-sigma cells, rounded to the sigma.
std::pair<std::string, std::string> ValueCells(const LimitResult& r) {
  if (!r.determined)
    return {(r.upper_bound ? "not determined (at most " + UpperBoundText(*r.upper_bound) + ")"
                           : std::string("not determined")) +
                ValueInDegHPerG(r),
            "-"};
  const Rounded v = RoundToSigma(r.value, r.sigma);
  return {v.value + ValueInDegHPerG(r), v.sigma.empty() ? "none" : v.sigma};
}

// The spec's warnings, ahead of the table: what the verdict rests on.
std::string WarningsSection(const Acceptance& acc, const Limits& limits) {
  if (acc.warnings.empty()) return "";
  std::string md = "## Warnings of the spec\n\n";
  md += acc.overall_reason.empty()
            ? std::string("The fit warned about its data (decision.on_warning: ") + OnWarningName(limits.on_warning) +
                  "; the verdict stands):\n\n"
            : "The fit warned about its data, so the verdict is INCONCLUSIVE (decision.on_warning: inconclusive):\n\n";
  for (const std::string& w : acc.warnings) md += "- " + MarkdownText(w) + "\n";
  return md + "\n";
}

}  // namespace

std::string ValueInDegHPerG(const LimitResult& r) {
  if (r.limit.key != "g_sensitivity_deg_s_per_g") return "";
  if (!r.determined)
    return r.upper_bound ? " (at most " + UpperBoundText(units::DegSToDegH(*r.upper_bound)) + " deg/h/g)" : "";
  const Rounded v = RoundToSigma(units::DegSToDegH(r.value),
                                 r.sigma ? std::optional<double>(units::DegSToDegH(*r.sigma)) : std::nullopt);
  return " (" + v.value + (v.sigma.empty() ? "" : " +/- " + v.sigma) + " deg/h/g)";
}

std::string DecisionRuleText(const Limits& limits) {
  char k[32];
  std::snprintf(k, sizeof k, "%g", limits.coverage_k);
  const std::string interval = std::string("the interval value +/- ") + k + " sigma";
  std::string rule;
  switch (limits.rule) {
    case DecisionRule::kThreeWay:
      rule = "Decision rule: iso14253 (ISO 14253-1, three-way): PASS when " + interval +
             " lies inside the limit, FAIL when it lies wholly outside, INCONCLUSIVE when it straddles a bound.";
      break;
    case DecisionRule::kGuardedAcceptance:
      rule = "Decision rule: guarded_acceptance (a supplier proving conformance): PASS only when " + interval +
             " lies inside the limit, else FAIL.";
      break;
    case DecisionRule::kSimple:
      rule = "Decision rule: simple: the value against the limit, no guard band.";
      break;
  }
  return rule + " P(outside) is the probability that the true value lies outside the limit (normal, from the value "
                "and its sigma). A value without a sigma is judged on the value alone" +
         std::string(limits.require_sigma ? " (here INCONCLUSIVE: --require-sigma)" : "") +
         ". A maximum within its noise floor never FAILs. A quantity the tests did not determine passes only on an "
         "upper bound inside the limit at the stated coverage, its confidence stated (a spec's noise bounds are at "
         "68%: under a larger coverage they cannot show a PASS). Values are rounded to their sigma.";
}

std::string AcceptanceRow(const LimitResult& r) {
  const std::string unit = UnitOf(r.limit.key);
  const auto [value, sigma] = ValueCells(r);
  const std::string margin = r.determined ? RoundToSigma(r.margin, r.sigma).value + " " + unit : "-";
  char ms[32] = "-", p[32] = "-";
  if (r.margin_sigmas) std::snprintf(ms, sizeof ms, "%.2f", *r.margin_sigmas);
  if (r.probability_outside) std::snprintf(p, sizeof p, "%.3g", *r.probability_outside);
  std::string basis = r.basis;
  if (r.limit.key == "eps_K_ppm" && r.determined)
    basis = (basis.empty() ? "" : basis + "; ") + ScaleFactorErrorWords(r.value, r.sigma);
  // A thermal limit's text ends in its temperatures: the unit goes before them.
  const size_t over = r.limit.T_range_C ? r.limit.text.find(" over [") : std::string::npos;
  const std::string limit = over == std::string::npos
                                ? r.limit.text + " " + unit
                                : r.limit.text.substr(0, over) + " " + unit + r.limit.text.substr(over);
  return "| " + MarkdownCode(r.limit.key, true) + " | " + MarkdownText(limit) + " | " + value +
         " | " + sigma + " | " + margin + " | " + ms + " | " + p + " | " + VerdictName(r.verdict) + " | " +
         (basis.empty() ? "-" : basis) + " |\n";
}

std::string AcceptanceReport(const Spec& spec, const std::string& spec_path, const Limits& limits,
                             const Acceptance& acc) {
  std::string md;
  md += "# Acceptance test: " + (spec.gyro_model.empty() ? std::string("gyro") : MarkdownText(spec.gyro_model)) +
        (spec.gyro_serial.empty() ? "" : " " + MarkdownText(spec.gyro_serial)) + "\n\n";
  md += std::string("**Overall verdict: ") + VerdictName(acc.overall) + "**" +
        (acc.overall_note.empty() ? "" : " (" + MarkdownText(acc.overall_note) + ")") + "\n\n";
  md += WarningsSection(acc, limits);
  md += "Spec: " + MarkdownCode(spec_path) + ". Limits: " + MarkdownCode(limits.path) + ".\n\n";
  md += DecisionRuleText(limits) + "\n\n";
  md += "| quantity | limit | value | 1-sigma | margin | margin / sigma | P(outside) | verdict | judged |\n";
  md += "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : acc.results) md += AcceptanceRow(r);
  md += "\n## Provenance of the spec\n\n";
  const std::vector<ProvenanceEntry> prov = ProvenanceEntries(spec);
  for (const auto& e : prov)
    md += e.is_data ? "- data: " + MarkdownCode(e.file) + " (SHA-256 " + MarkdownText(e.sha256) + ", " +
                          std::to_string(e.rows) + " rows)\n"
                    : "- " + e.key + ": " + MarkdownCode(e.text) + "\n";
  if (prov.empty()) md += "- the spec records no provenance (a nominal or hand-written spec)\n";
  return md;
}

}  // namespace gyrocal
