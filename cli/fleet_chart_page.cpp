// The page of `gyrocal fleet chart --out`: a parameter's Shewhart, EWMA and
// CUSUM charts (report/svg_plot.h) over years since its first test date, and the
// points outside their limits.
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
  std::string page = "<h2>" + XmlEscape(c.name) + (c.lot.empty() ? "" : ", lot " + XmlEscape(c.lot)) + "</h2>\n" +
                     shewhart.Render() + "\n" + ewma.Render() + "\n" + cusum.Render() + "\n<p>Points outside:</p><ul>\n";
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
    h += "<tr><td><code>" + XmlEscape(p.name) + "</code> (" + XmlEscape(p.unit) + ")</td><td>" +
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

std::string ChartPage(const fleet::ParameterChart& c) {
  return PageHead(c.name) + ChartSection(c) + "</body></html>\n";
}

}  // namespace gyrocal::cli
