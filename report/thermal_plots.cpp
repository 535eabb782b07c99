#include "report/thermal_plots.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "calib/model.h"
#include "calib/thermal.h"
#include "io/number.h"
#include "report/rounding.h"
#include "report/svg_plot.h"

namespace gyrocal {

const std::vector<StationFitRow>& FittedStations(const Spec& spec) {
  static const std::vector<StationFitRow> kNone;
  const RunFitSummary* run = spec.fit && spec.fit->per_run.size() == 1 ? spec.fit->First() : nullptr;
  return run ? run->stations : kNone;
}

double StationSigma_deg_h(const StationFitRow& st) {
  return st.normalized != 0 ? std::abs(st.residual_deg_h / st.normalized) : 0.0;
}

namespace {

// A measured point with its 1-sigma bar.
void AddPoint(double x, double y, double sigma, SvgSeries* s) {
  s->x.push_back(x);
  s->y.push_back(y);
  s->y_lo.push_back(y - sigma);
  s->y_hi.push_back(y + sigma);
}

// The temperatures a curve is drawn over: those the fit saw and the
// points', at least T_ref -/+ 1 degC.
void Widen(const Spec& spec, const std::vector<double>& temps, double* t0, double* t1) {
  *t0 = spec.T_ref_C - 1;
  *t1 = spec.T_ref_C + 1;
  if (const auto span = FitTemperatureSpan_C(spec)) {
    *t0 = std::min(*t0, (*span)[0]);
    *t1 = std::max(*t1, (*span)[1]);
  }
  for (double T : temps) {
    *t0 = std::min(*t0, T);
    *t1 = std::max(*t1, T);
  }
}

// The fitted curve over [t0, t1] and, where its terms are determined with
// sigmas, its 2-sigma band (first, so it lies behind).
void AddCurve(const Spec& spec, ThermalCurveKind kind, const std::string& name, double t0, double t1, SvgChart* c) {
  const ThermalCurve curve = ThermalCurveOf(spec, kind);
  SvgSeries band, line;
  band.area = true;
  band.color = line.color = "#c0392b";
  band.label = "2-sigma band";
  line.points = false;
  line.label = "fitted curve";
  const bool with_band = curve.Determined() && curve.has_sigma;
  // The legend's column is narrow: the curve's formula and why it has no
  // band go into the title.
  c->title += ": " + name;
  if (!curve.Determined()) c->title += " (no band: " + curve.undetermined_term + " undetermined)";
  const ModelBlocks held = spec.Blocks();  // an undetermined term's curve: where the model holds it
  for (int i = 0; i <= 100; ++i) {
    const double T = t0 + (t1 - t0) * i / 100.0;
    const ThermalCurvePoint p = curve.At(T);
    const double y = curve.Determined() ? p.value
                     : kind == ThermalCurveKind::kBias ? ThermalBias_deg_h(held.bias, T - spec.T_ref_C)
                                                       : ThermalScaleFactorError_ppm(held.sf, T - spec.T_ref_C);
    line.x.push_back(T);
    line.y.push_back(y);
    if (!with_band) continue;
    AddPoint(T, y, 2.0 * p.sigma.value_or(0.0), &band);
  }
  if (with_band) c->series.push_back(band);
  c->series.push_back(line);
}

}  // namespace

std::string BiasTemperaturePlot(const Spec& spec) {
  SvgChart c;
  c.title = "Bias against temperature";
  c.x_label = "temperature [degC]";
  c.y_label = "bias [deg/h]";
  SvgSeries pts;
  pts.label = "station, 1-sigma";
  const ModelBlocks b = spec.Blocks();
  std::vector<double> temps;
  for (const StationFitRow& st : FittedStations(spec)) {
    if (st.table_rate_deg_s != 0.0) continue;
    AddPoint(st.temp_C, ThermalBias_deg_h(b.bias, st.temp_C - spec.T_ref_C) + st.residual_deg_h,
             StationSigma_deg_h(st), &pts);
    temps.push_back(st.temp_C);
  }
  double t0, t1;
  Widen(spec, temps, &t0, &t1);
  AddCurve(spec, ThermalCurveKind::kBias, "D_F + D_T1 dT + D_T2 dT^2", t0, t1, &c);
  c.series.insert(c.series.begin(), pts);
  return c.Render();
}

std::string ScaleFactorTemperaturePlot(const Spec& spec) {
  SvgChart c;
  c.title = "Scale-factor error against temperature";
  c.x_label = "temperature [degC]";
  c.y_label = "eps_K [ppm]";
  SvgSeries pts;
  pts.label = "rate-table station, 1-sigma";
  const ModelBlocks b = spec.Blocks();
  std::vector<double> temps;
  for (const StationFitRow& st : FittedStations(spec)) {
    if (!st.rate_table || st.reference_rate_deg_h == 0) continue;
    const double to_ppm = 1e6 / st.reference_rate_deg_h;  // signed: a residual along the input lowers eps_K
    AddPoint(st.temp_C, ThermalScaleFactorError_ppm(b.sf, st.temp_C - spec.T_ref_C) - st.residual_deg_h * to_ppm,
             StationSigma_deg_h(st) * std::abs(to_ppm), &pts);
    temps.push_back(st.temp_C);
  }
  double t0, t1;
  Widen(spec, temps, &t0, &t1);
  AddCurve(spec, ThermalCurveKind::kScaleFactorError, "eps_K0 + eps_K_T1 dT", t0, t1, &c);
  c.series.insert(c.series.begin(), pts);
  return c.Render();
}

namespace {

template <typename X>
std::string ResidualPlot(const Spec& spec, const char* title, const char* x_label, X x_of) {
  SvgChart c;
  c.title = title;
  c.x_label = x_label;
  c.y_label = "residual [deg/h]";
  SvgSeries pts, segs;
  pts.label = "station, 1-sigma";
  segs.label = "ramp segment, 1-sigma";
  segs.color = "#d35400";
  for (const StationFitRow& st : FittedStations(spec)) {
    if (st.temp_segments.empty()) AddPoint(x_of(st), st.residual_deg_h, StationSigma_deg_h(st), &pts);
    for (const auto& g : st.temp_segments) {
      StationFitRow at = st;  // the segment's temperature and rate where x_of reads them
      at.temp_C = g.temp_C;
      at.temp_rate_C_per_min = g.temp_rate_C_per_min;
      AddPoint(x_of(at), g.residual_deg_h, g.sigma_deg_h, &segs);
    }
  }
  c.series.push_back(pts);
  if (!segs.x.empty()) c.series.push_back(segs);
  return c.Render();
}

}  // namespace

std::string ResidualTemperaturePlot(const Spec& spec) {
  return ResidualPlot(spec, "Residuals against temperature", "temperature [degC]",
                      [](const StationFitRow& st) { return st.temp_C; });
}

std::string ResidualTemperatureRatePlot(const Spec& spec) {
  return ResidualPlot(spec, "Residuals against temperature rate", "temperature rate [degC/min]",
                      [](const StationFitRow& st) { return st.temp_rate_C_per_min; });
}

namespace {

using J = nlohmann::ordered_json;

std::string ValueCells(const J& v) {
  const Rounded r = RoundToSigma(v.at("value").get<double>(), v.at("sigma").get<double>());
  return "<td class=\"num\">" + r.value + "</td><td class=\"num\">&plusmn; " + r.sigma + "</td>";
}

std::string HysteresisRow(const std::string& what, const J& v, const std::string& note) {
  // Undetermined, or held (a D_Tdot not shown by the data makes the model's
  // part exactly 0): the note says which, no sigma is shown.
  const bool held = !v.value("undetermined", false) && v.value("sigma", 0.0) == 0.0 && v.contains("note");
  const std::string cells =
      v.value("undetermined", false) ? "<td colspan=\"2\" class=\"und\">" + XmlEscape(v.value("note", std::string())) + "</td>"
      : held ? "<td colspan=\"2\" class=\"und\">" + FormatDouble(v.at("value").get<double>()) + ": " +
                   XmlEscape(v.value("note", std::string())) + "</td>"
             : ValueCells(v);
  return "<tr><td>" + what + "</td>" + cells + "<td>deg/h</td><td>" + XmlEscape(note) + "</td></tr>\n";
}

}  // namespace

std::string ThermalHysteresisHtml(const Spec& spec) {
  for (const auto& [key, text] : spec.extra) {
    if (key != "thermal_hysteresis") continue;
    const J h = J::parse(text, nullptr, false);
    if (h.is_discarded()) return "";
    std::string out = "<h3>Thermal hysteresis: heating against cooling</h3>\n";
    if (h.value("undetermined", false))
      return out + "<p class=\"und\">undetermined: " + XmlEscape(h.value("why", std::string())) + "</p>\n";
    const J& T = h.at("T_range_C");
    const std::string range = FormatDouble(std::round(T.at(0).get<double>() * 10) / 10) + " to " +
                              FormatDouble(std::round(T.at(1).get<double>() * 10) / 10) + " degC";
    const auto rate = [&](const char* ramp) {
      return FormatDouble(std::round(h.at(ramp).at("rate_C_per_min").get<double>() * 1000) / 1000);
    };
    out += "<table><tr><th>figure</th><th>value</th><th>1-sigma</th><th>unit</th><th>how</th></tr>\n";
    out += HysteresisRow("bias heating minus bias cooling, at equal temperature", h.at("measured_deg_h"),
                         "measured over " + range + " (heating " + rate("heating") + ", cooling " + rate("cooling") +
                             " degC/min)");
    out += HysteresisRow("the model's part, D_Tdot (rate heating - rate cooling)", h.at("model_deg_h"),
                         "bias_Tdot_deg_h_per_C_min times the rates' difference");
    out += HysteresisRow("beyond the model", h.at("beyond_model_deg_h"), "the ramps' mean residuals' difference");
    return out + "</table>\n";
  }
  return "";
}

}  // namespace gyrocal
