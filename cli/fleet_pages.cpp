// What the fleet commands show: a parameter's Shewhart, EWMA and CUSUM charts
// (report/svg_plot.h) over years since its first test date with the points
// outside their limits (`fleet chart --out`), and a lot's table and page
// (`fleet lot`, `--report`).
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "calib/error.h"
#include "fleet/spec_record.h"
#include "fleet_commands.h"
#include "report/svg_plot.h"

namespace gyrocal::cli {

namespace {

SvgSeries Line(const std::string& label, const std::string& color, const std::vector<double>& x,
               const std::vector<double>& y, bool dashed) {
  SvgSeries s{label, color, false, dashed, x, y, {}, {}};
  return s;
}

}  // namespace

std::string ChartSection(const fleet::ParameterChart& c) {
  const fleet::ControlChart& k = c.chart;
  const int64_t first = *fleet::DaysOfIsoDate(c.points.front().test_date);
  std::vector<double> t, v;
  for (const auto& p : c.points) {
    t.push_back((*fleet::DaysOfIsoDate(p.test_date) - first) / 365.25);
    v.push_back(*p.parameter.value);
  }
  const std::vector<double> ends{t.front(), t.back()};
  const std::string x_label = "years since " + c.points.front().test_date, y_label = c.name + " (" + c.unit + ")";
  SvgChart shewhart{"Shewhart individuals: " + c.name, x_label, y_label, false, false, {}, {}};
  shewhart.series = {SvgSeries{"values", "#1f3a93", true, false, t, v, {}, {}},
                     Line("center", "#555555", ends, {k.center, k.center}, false),
                     Line("center +/- 3 sigma", "#c0392b", ends, {k.ShewhartHi(), k.ShewhartHi()}, true),
                     Line("", "#c0392b", ends, {k.ShewhartLo(), k.ShewhartLo()}, true)};
  SvgChart ewma{"EWMA (lambda " + MessageNumber(k.lambda) + ", L " + MessageNumber(k.L) + "): " + c.name, x_label,
                y_label, false, false, {}, {}};
  ewma.series = {SvgSeries{"EWMA", "#1f3a93", true, false, t, k.ewma, {}, {}},
                 Line("limits", "#c0392b", t, k.ewma_hi, true), Line("", "#c0392b", t, k.ewma_lo, true)};
  const double h = k.cusum_h * k.sigma;
  SvgChart cusum{"CUSUM (k " + MessageNumber(k.cusum_k) + " sigma, h " + MessageNumber(k.cusum_h) + " sigma): " + c.name,
                 x_label, c.name + ": C+ up, C- down (" + c.unit + ")", false, false, {}, {}};
  std::vector<double> down;
  for (double lo : k.cusum_lo) down.push_back(-lo);
  cusum.series = {SvgSeries{"C+", "#1f3a93", true, false, t, k.cusum_hi, {}, {}},
                  SvgSeries{"-C-", "#16a085", true, false, t, down, {}, {}},
                  Line("+/- h", "#c0392b", ends, {h, h}, true), Line("", "#c0392b", ends, {-h, -h}, true)};
  std::string page = "<h2>" + XmlEscape(c.name) + (c.lot.empty() ? "" : ", lot " + XmlEscape(c.lot)) + "</h2>\n";
  if (k.constant)
    return page + "<p>Every value equal (" + MessageNumber(k.center) + " " + XmlEscape(c.unit) +
           ", sigma 0): no control limits, no point outside.</p>\n";
  page += shewhart.Render() + "\n" + ewma.Render() + "\n" + cusum.Render() + "\n<p>Points outside:</p><ul>\n";
  if (k.shewhart_outside.empty() && k.ewma_outside.empty() && k.cusum_outside.empty()) page += "<li>none</li>\n";
  for (size_t i : k.shewhart_outside)
    page += "<li>Shewhart: " + XmlEscape(c.points[i].serial) + " " + c.points[i].test_date + "</li>\n";
  for (size_t i : k.ewma_outside)
    page += "<li>EWMA: " + XmlEscape(c.points[i].serial) + " " + c.points[i].test_date + "</li>\n";
  for (size_t i : k.cusum_outside)
    page += "<li>CUSUM: " + XmlEscape(c.points[i].serial) + " " + c.points[i].test_date + "</li>\n";
  return page + "</ul>\n";
}

namespace {

std::string PageHead(const std::string& title) {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + XmlEscape(title) +
         "</title><style>table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px}"
         "td.num{text-align:right}</style></head><body>\n";
}

std::string Cell(const std::optional<double>& x) {
  return "<td class=\"num\">" + (x ? MessageNumber(*x) : std::string("-")) + "</td>";
}

std::string Names(const std::vector<std::string>& serials) {
  std::string out;
  for (const std::string& s : serials) out += (out.empty() ? "" : ", ") + XmlEscape(s);
  return "<td>" + (out.empty() ? std::string("-") : out) + "</td>";
}

std::string LotTable(const fleet::LotReport& r) {
  std::string h = "<table><tr><th>parameter</th><th>limit</th><th>n</th><th>mean</th><th>sd</th><th>Cp</th>"
                  "<th>Cpk</th><th>Cpk 95% (Bissell)</th><th>outside</th><th>inconclusive</th><th>outliers</th>"
                  "<th>not measured</th></tr>\n";
  for (const fleet::LotParameter& p : r.parameters) {
    const fleet::Capability& c = p.capability;
    const std::string ci = c.cpk_ci95 ? "[" + MessageNumber((*c.cpk_ci95)[0]) + ", " + MessageNumber((*c.cpk_ci95)[1]) + "]"
                                      : "-";
    h += "<tr><td><code>" + XmlEscape(p.name) + "</code>" + (p.unit.empty() ? "" : " (" + XmlEscape(p.unit) + ")") +
         "</td><td>" +
         XmlEscape(p.limit_text) + "</td><td class=\"num\">" + std::to_string(c.n) + "</td>" +
         Cell(c.n ? std::optional<double>(c.mean) : std::nullopt) +
         Cell(c.n > 1 ? std::optional<double>(c.sd) : std::nullopt) + Cell(c.cp) + Cell(c.cpk) + "<td>" + ci + "</td>" +
         Names(p.outside) + Names(p.inconclusive) + Names(p.outliers) + Names(p.not_measured) + "</tr>\n";
  }
  return h + "</table>\n";
}

}  // namespace

std::string LotPage(const fleet::LotReport& r, const fleet::Registry& registry) {
  std::string h = PageHead("lot " + r.lot) + "<h1>Lot " + XmlEscape(r.lot) + ": " + VerdictName(r.verdict) +
                  "</h1>\n<p>" + std::to_string(r.n) + " units, each at its latest calibration. Rule: " +
                  XmlEscape(r.rule) + ".</p>\n" + LotTable(r);
  std::string reasons;
  for (const fleet::LotUnit& u : r.units)
    if (!u.reason.empty())
      reasons += "<li>" + XmlEscape(u.serial) + ": " + VerdictName(u.verdict) + ": " + XmlEscape(u.reason) + "</li>\n";
  if (!reasons.empty()) h += "<p>Units whose verdict is not their rows':</p><ul>\n" + reasons + "</ul>\n";
  // The charts of each judged parameter over the lot's calibrations, in test-date order.
  std::string none;
  for (const fleet::LotParameter& p : r.parameters) {
    try {
      h += ChartSection(fleet::ChartOfParameter(registry, p.name, r.lot));
    } catch (const Error& e) {
      none += "<li><code>" + XmlEscape(p.name) + "</code>: " + XmlEscape(e.what()) + "</li>\n";
    }
  }
  if (!none.empty()) h += "<p>No chart:</p><ul>\n" + none + "</ul>\n";
  return h + "</body></html>\n";
}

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

}  // namespace

void PrintLotTable(const fleet::LotReport& r) {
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


std::string ChartPage(const fleet::ParameterChart& c) {
  return PageHead(c.name) + ChartSection(c) + "</body></html>\n";
}

}  // namespace gyrocal::cli
