// gyrocal fleet lot --db D --lot L --limits LIMITS [--rule every-unit|variables] [--aql PCT] [--report lot.html]
//                   [--format table|json]
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "calib/error.h"
#include "cli.h"
#include "fleet/lot.h"
#include "fleet_commands.h"
#include "io/atomic_file.h"
#include "io/limits_io.h"
#include "io/sha256.h"

namespace gyrocal::cli {

namespace {

std::string Num(const std::optional<double>& x) {
  if (!x) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", *x);
  return b;
}

std::string Serials(const std::vector<std::string>& s) {
  std::string out;
  for (const auto& x : s) out += (out.empty() ? "" : ",") + x;
  return out.empty() ? "-" : out;
}

void PrintTable(const fleet::LotReport& r) {
  std::printf("lot %s: %d units\n", r.lot.c_str(), r.n);
  std::printf("%-24s %-4s %-12s %-10s %-6s %-6s %-17s %-12s %-12s %s\n", "parameter", "n", "mean", "sd", "Cp", "Cpk",
              "Cpk 95% (Bissell)", "outside", "inconclusive", "outliers");
  for (const fleet::LotParameter& p : r.parameters) {
    const fleet::Capability& c = p.capability;
    const std::string ci = c.cpk_ci95 ? "[" + Num((*c.cpk_ci95)[0]) + ", " + Num((*c.cpk_ci95)[1]) + "]" : "-";
    std::printf("%-24s %-4d %-12s %-10s %-6s %-6s %-17s %-12s %-12s %s\n", p.name.c_str(), c.n,
                Num(c.n ? std::optional<double>(c.mean) : std::nullopt).c_str(),
                Num(c.n > 1 ? std::optional<double>(c.sd) : std::nullopt).c_str(), Num(c.cp).c_str(),
                Num(c.cpk).c_str(), ci.c_str(), Serials(p.outside).c_str(),
                Serials(p.inconclusive).c_str(), Serials(p.outliers).c_str());
    if (r.options.rule == fleet::LotRule::kVariables && !p.plan_reason.empty())
      std::printf("  variables plan: k %s: %s (%s)\n", Num(p.plan_k).c_str(), VerdictName(p.plan_verdict),
                  p.plan_reason.c_str());
    else if (r.options.rule == fleet::LotRule::kVariables)
      std::printf("  variables plan: k %s, Q_U %s, Q_L %s: %s\n", Num(p.plan_k).c_str(), Num(p.q_upper).c_str(),
                  Num(p.q_lower).c_str(), VerdictName(p.plan_verdict));
  }
  for (const fleet::LotUnit& u : r.units)
    if (!u.reason.empty()) std::printf("unit %s: %s: %s\n", u.serial.c_str(), VerdictName(u.verdict), u.reason.c_str());
  std::printf("rule: %s\nlot verdict: %s\n", r.rule.c_str(), VerdictName(r.verdict));
}

}  // namespace

int RunFleetLot(int argc, char** argv) {
  po::options_description desc("options");
  std::string db, lot, limits_path, format = "table", rule = "every-unit", report;
  fleet::LotRuleOptions options;
  double aql_pct = 100 * options.aql;
  desc.add_options()
      ("db", po::value(&db)->required(), "the registry: sqlite:PATH")
      ("lot", po::value(&lot)->required(), "the lot")
      ("limits", po::value(&limits_path)->required(), "procurement limits (gyrocal_limits: 1)")
      ("rule", po::value(&rule), "the lot's acceptance: every-unit (each unit PASS) or variables (a Z1.9-like plan)")
      ("aql", po::value(&aql_pct), "the variables plan's AQL, percent nonconforming (default 1)")
      ("report", po::value(&report), "the lot's page (HTML): the table and each parameter's control charts")
      ("format", po::value(&format), "table or json");
  po::variables_map vm;
  if (!ParseOptions(argc, argv,
                    "gyrocal fleet lot --db D --lot L --limits LIMITS [--rule every-unit|variables] [--aql PCT] "
                    "[--report lot.html] [--format table|json]",
                    desc, &vm))
    return 0;
  if (format != "table" && format != "json") BadOptionValue("--format", format, "table or json");
  if (rule != "every-unit" && rule != "variables") BadOptionValue("--rule", rule, "every-unit or variables");
  if (!(aql_pct > 0 && aql_pct < 50)) BadOptionValue("--aql", MessageNumber(aql_pct), "a percentage in (0, 50)");
  RefuseEmptyValues(vm, {"lot"});
  RefuseOutputsOverDatabase(db, vm);
  options.rule = rule == "variables" ? fleet::LotRule::kVariables : fleet::LotRule::kEveryUnit;
  options.aql = aql_pct / 100;
  const Limits limits = ReadLimits(limits_path);
  // Opened first: a report that cannot be written stops the run before the
  // lot's results are recorded.
  std::optional<AtomicOutput> page;
  if (!report.empty()) page.emplace(report);
  fleet::Registry registry(db, false);
  const fleet::LotReport r = fleet::EvaluateLot(&registry, lot, limits, options, Sha256OfFile(limits_path), NowUtc());
  if (page) {
    page->Write(LotPage(r, registry));
    page->Commit();
    SayWritten("gyrocal: wrote %s\n", report.c_str());
  }
  if (format == "json") std::cout << fleet::LotToJson(r).dump(2) << "\n";
  else PrintTable(r);
  return ExitCodeOf(r.verdict);
}

}  // namespace gyrocal::cli
