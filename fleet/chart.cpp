// A parameter's control charts over the registry (Shewhart individuals and
// EWMA, fleet/statistics.h ChartOf).
#include "calib/error.h"
#include "fleet/lot.h"

namespace gyrocal::fleet {

ParameterChart ChartOfParameter(const Registry& registry, const std::string& name, const std::string& lot) {
  ParameterChart c;
  c.name = name, c.lot = lot;
  std::vector<double> values;
  const std::vector<Registry::ParameterPoint> series = registry.ParameterSeries(name, lot);
  if (series.empty())
    throw Error("no parameter " + QuotedField(name) + " in the registry" +
                (lot.empty() ? "" : " for lot " + QuotedField(lot)) +
                ": a chart is of a stored parameter (a spec's key, x.KEY for a triad's gyro), not of a figure the "
                "limits derive from several (such as g_sensitivity_deg_s_per_g)");
  for (const Registry::ParameterPoint& p : series) {
    const ParameterRow& r = p.parameter;
    c.unit = r.unit;
    if (!Measured(r)) continue;
    c.points.push_back(p);
    values.push_back(*r.value);
  }
  const auto chart = ChartOf(values);
  if (!chart)
    throw Error("parameter " + QuotedField(name) + (lot.empty() ? "" : " of lot " + QuotedField(lot)) + " has " +
                std::to_string(values.size()) + " measured value(s) in the registry: a chart needs two");
  c.chart = *chart;
  return c;
}

nlohmann::ordered_json ChartToJson(const ParameterChart& c) {
  const ControlChart& k = c.chart;
  const auto outside = [&](const std::vector<size_t>& idx) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (size_t i : idx)
      a.push_back({{"serial", c.points[i].serial}, {"model", c.points[i].model}, {"test_date", c.points[i].test_date},
                   {"value", *c.points[i].parameter.value}});
    return a;
  };
  nlohmann::ordered_json j{{"parameter", c.name}, {"unit", c.unit}, {"lot", c.lot}, {"n", c.points.size()},
                           {"center", k.center}, {"sigma", k.sigma}, {"constant", k.constant},
                           {"sigma_method", "mean moving range / 1.128"},
                           {"shewhart", {{"lcl", k.ShewhartLo()}, {"ucl", k.ShewhartHi()},
                                         {"outside", outside(k.shewhart_outside)}}},
                           {"ewma", {{"lambda", k.lambda}, {"L", k.L}, {"outside", outside(k.ewma_outside)}}},
                           {"cusum", {{"k_sigma", k.cusum_k}, {"h_sigma", k.cusum_h}, {"h", k.cusum_h * k.sigma},
                                      {"outside", outside(k.cusum_outside)}}}};
  j["points"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < c.points.size(); ++i)
    j["points"].push_back({{"serial", c.points[i].serial}, {"model", c.points[i].model}, {"test_date", c.points[i].test_date},
                           {"value", *c.points[i].parameter.value}, {"ewma", k.ewma[i]},
                           {"ewma_lcl", k.ewma_lo[i]}, {"ewma_ucl", k.ewma_hi[i]},
                           {"cusum_hi", k.cusum_hi[i]}, {"cusum_lo", k.cusum_lo[i]}});
  return j;
}

}  // namespace gyrocal::fleet
