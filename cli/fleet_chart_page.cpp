// The page of `gyrocal fleet chart --out`: a parameter's Shewhart, EWMA and
// CUSUM charts (report/svg_plot.h) over years since its first test date, and the
// points outside their limits.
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

std::string ChartPage(const fleet::ParameterChart& c) {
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
  std::string page = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + XmlEscape(c.name) +
                     "</title></head><body>\n<h1>" + XmlEscape(c.name) + (c.lot.empty() ? "" : ", lot " + XmlEscape(c.lot)) +
                     "</h1>\n" + shewhart.Render() + "\n" + ewma.Render() + "\n" + cusum.Render() +
                     "\n<p>Points outside:</p><ul>\n";
  for (size_t i : k.shewhart_outside)
    page += "<li>Shewhart: " + XmlEscape(c.points[i].serial) + " " + c.points[i].test_date + "</li>\n";
  for (size_t i : k.ewma_outside)
    page += "<li>EWMA: " + XmlEscape(c.points[i].serial) + " " + c.points[i].test_date + "</li>\n";
  for (size_t i : k.cusum_outside)
    page += "<li>CUSUM: " + XmlEscape(c.points[i].serial) + " " + c.points[i].test_date + "</li>\n";
  return page + "</ul></body></html>\n";
}

}  // namespace gyrocal::cli
