#include "report/acceptance_report.h"

#include <cmath>
#include <cstdio>

#include "io/number.h"
#include "io/spec_io.h"

namespace gyrocal {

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
    const std::string unit = UnitOfKey(r.limit.key);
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
