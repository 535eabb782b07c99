// The spec sheet in the layout of the IEEE 952 specification format: scale
// factor, bias, input-axis alignment, drift and noise, environmental
// sensitivities; every value with its 1-sigma and unit, and three inline SVG
// plots. One self-contained HTML file (no scripts, no external resources).
#include "report/spec_sheet.h"

#include <cmath>
#include <cstdio>

#include "io/number.h"
#include "io/spec_io.h"
#include "calib/units.h"
#include "report/svg_plot.h"
#include "calib/model.h"
#include "calib/noise.h"

namespace gyrocal {

namespace {

std::string Cell(const Estimate& e) {
  if (e.undetermined) return "<td colspan=\"2\" class=\"und\">undetermined: the tests did not determine it</td>";
  char b[160], sig[48] = "nominal (no sigma)";
  if (e.sigma) std::snprintf(sig, sizeof sig, "&plusmn; %.3g", *e.sigma);
  std::snprintf(b, sizeof b, "<td class=\"num\">%.6g</td><td class=\"num\">%s</td>", e.value, sig);
  return b;
}

std::string Row(const std::string& what, const Estimate& e, const char* unit, const char* key) {
  return "<tr><td>" + what + "</td>" + Cell(e) + "<td>" + unit + "</td><td><code>" + key + "</code></td></tr>\n";
}

std::string ParamRow(const Spec& s, const std::string& what, const char* key) {
  const int i = ParamIndex(key);
  return Row(what, s.parameters[i], kParams[i].unit, key);
}
std::string NoiseRow(const Spec& s, const std::string& what, int k) {
  return Row(what, s.noise[k], kNoise[k].unit, kNoise[k].key);
}

const char* kTableHead =
    "<table><tr><th>characteristic</th><th>value</th><th>1-sigma</th><th>unit</th><th>spec key</th></tr>\n";

// The per-station residuals of a one-run fit; none in a nominal spec, nor for
// several runs (whose residuals differ run to run).
const std::vector<StationFitRow>& FittedStations(const Spec& spec) {
  static const std::vector<StationFitRow> kNone;
  const RunFitSummary* run = spec.fit && spec.fit->per_run.size() == 1 ? spec.fit->First() : nullptr;
  return run ? run->stations : kNone;
}

std::string ScaleFactorPlot(const Spec& spec) {
  SvgChart c;
  c.title = "Scale-factor residuals of the rate-table stations";
  c.x_label = "table rate [deg/s]";
  c.y_label = "residual / input [ppm]";
  SvgSeries s;
  s.label = "station";
  for (const StationFitRow& st : FittedStations(spec)) {
    if (!st.rate_table || st.reference_rate_deg_h == 0) continue;
    s.x.push_back(st.table_rate_deg_s);
    s.y.push_back(1e6 * st.residual_deg_h / std::abs(st.reference_rate_deg_h));
  }
  c.series.push_back(s);
  return c.Render();
}

std::string BiasPlot(const Spec& spec) {
  SvgChart c;
  c.title = "Bias against temperature";
  c.x_label = "temperature [degC]";
  c.y_label = "bias [deg/h]";
  SvgSeries pts;
  pts.label = "static stations";
  double t0 = spec.T_ref_C - 1, t1 = spec.T_ref_C + 1;
  for (const StationFitRow& st : FittedStations(spec)) {
    if (st.table_rate_deg_s != 0.0) continue;
    pts.x.push_back(st.temp_C);
    pts.y.push_back(st.model_bias_deg_h + st.residual_deg_h);
    t0 = std::min(t0, st.temp_C);
    t1 = std::max(t1, st.temp_C);
  }
  SvgSeries line;
  line.label = "fitted D_F + E(T)";
  line.points = false;
  line.color = "#c0392b";
  const ModelBlocks b = spec.Blocks();
  for (int i = 0; i <= 50; ++i) {
    const double T = t0 + (t1 - t0) * i / 50.0, d = T - spec.T_ref_C;
    line.x.push_back(T);
    ModelConditions at_T;  // a static station: no temperature rate
    at_T.dT_C = d;
    line.y.push_back(Drift_deg_h(b.bias, at_T));
  }
  c.series.push_back(pts);
  c.series.push_back(line);
  return c.Render();
}

std::string AllanPlot(const Spec& spec, const AllanTable* table) {
  SvgChart c;
  c.title = "Allan deviation";
  c.x_label = "tau [s]";
  c.y_label = "Allan deviation [deg/h]";
  c.log_x = c.log_y = true;
  // The spec's noise terms as lines; an undetermined one is not drawn.
  NoiseTerms model;
  for (int k = 0; k < kNoiseSize; ++k)
    if (!spec.noise[k].undetermined && spec.noise[k].value > 0)
      model[static_cast<NoiseIndex>(k)] = spec.noise[k].value;
  double lo = 0.01, hi = 1e4;
  if (table) {
    SvgSeries s;
    s.label = "ADEV, 68% bounds";
    s.x = table->tau;
    s.y = table->adev;
    s.y_lo = table->lo;
    s.y_hi = table->hi;
    c.series.push_back(s);
    lo = table->tau.front();
    hi = table->tau.back();
  }
  const char* names[] = {"Q", "N", "B", "K", "R", "Gauss-Markov"};
  const char* colors[] = {"#8e44ad", "#27ae60", "#d35400", "#2980b9", "#7f8c8d", "#16a085"};
  SvgSeries total;
  total.label = "spec total";
  total.points = false;
  total.color = "#c0392b";
  for (int i = 0; i <= 100; ++i) {
    const double tau = lo * std::pow(hi / lo, i / 100.0);
    total.x.push_back(tau);
    total.y.push_back(std::sqrt(NoiseAvar_deg_h2(model, tau)));
  }
  if (NoiseAvar_deg_h2(model, lo) > 0) c.series.push_back(total);
  for (int k = 0; k <= kMarkovSigma_deg_h; ++k) {
    if (!(model[static_cast<NoiseIndex>(k)] > 0)) continue;
    if (k == kMarkovSigma_deg_h && !(model[kMarkovTau_s] > 0)) continue;
    SvgSeries t;
    t.label = names[k];
    t.points = false;
    t.dashed = true;
    t.color = colors[k];
    for (int i = 0; i <= 100; ++i) {
      const double tau = lo * std::pow(hi / lo, i / 100.0);
      t.x.push_back(tau);
      t.y.push_back(std::sqrt(TermAvar_deg_h2(model, static_cast<NoiseIndex>(k), tau)));
    }
    c.series.push_back(t);
  }
  return c.Render();
}

std::string Ieee952Row(const char* name, const Ieee952Figure& e) {
  if (e.undetermined)
    return std::string("<tr><td>") + name + "</td><td colspan=\"3\" class=\"und\">undetermined: " +
           XmlEscape(e.why) + "</td></tr>\n";
  char b[64], sig[48] = "-";
  std::snprintf(b, sizeof b, "%.8g", e.value);
  if (e.sigma) std::snprintf(sig, sizeof sig, "&plusmn; %.3g", *e.sigma);
  return std::string("<tr><td>") + name + "</td><td class=\"num\">" + b + "</td><td class=\"num\">" + sig +
         "</td><td>" + XmlEscape(e.note.empty() ? e.unit : e.note) + "</td></tr>\n";
}

std::string Ieee952Rows(const Spec& spec) {
  if (!spec.ieee952) return "<p>No rate-table figures in this spec (not a fitted spec).</p>\n";
  const Ieee952Section& f = *spec.ieee952;
  if (f.undetermined) return "<p>IEEE 952 scale-factor figures: undetermined (" + XmlEscape(f.why) + ").</p>\n";
  return "<table><tr><th>IEEE 952 figure</th><th>value</th><th>1-sigma</th><th>note</th></tr>\n" +
         Ieee952Row("scale factor", f.scale_factor) +
         Ieee952Row("scale-factor error, ppm", f.scale_factor_error_ppm) +
         Ieee952Row("scale-factor nonlinearity, ppm", f.nonlinearity_ppm) +
         Ieee952Row("scale-factor asymmetry, ppm", f.asymmetry_ppm) + "</table>\n";
}

}  // namespace

std::string SpecSheetHtml(const Spec& s, const std::string& spec_path, const AllanTable* table) {
  const std::string name = (s.gyro_model.empty() ? "gyro" : s.gyro_model) + (s.gyro_serial.empty() ? "" : " " + s.gyro_serial);

  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Spec sheet: " + XmlEscape(name) +
       "</title>\n<style>\n"
       "body{font-family:sans-serif;margin:2em auto;max-width:60em;color:#222}\n"
       "h1{border-bottom:2px solid #1f3a93;padding-bottom:.2em} h2{color:#1f3a93;margin-top:1.6em}\n"
       "table{border-collapse:collapse;margin:.5em 0} td,th{border:1px solid #bbb;padding:.25em .6em}\n"
       "th{background:#eef1f8;text-align:left} td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
       "td.und{color:#a0522d;font-style:italic} .plot{margin:1em 0} code{font-size:90%}\n"
       "</style></head><body>\n";
  h += "<h1>Single-axis FOG specification: " + XmlEscape(name) + "</h1>\n";
  h += "<p>Regenerated by gyrocal from <code>" + XmlEscape(spec_path) +
       "</code>, in the layout of the IEEE Std 952-1997 specification format. Model: "
       "w_out = (I + E + D) / (1 + 1e-6 eps_K); reference temperature T_ref = " +
       FormatDouble(s.T_ref_C) + " degC. 1-sigma uncertainties; a positive eps_K makes the output smaller.</p>\n";
  h += "<h2>1. Scale factor</h2>\n" + std::string(kTableHead);
  h += ParamRow(s, "scale-factor error eps_K", "eps_K_ppm");
  h += ParamRow(s, "scale-factor asymmetry term", "eps_K_asym_ppm");
  h += ParamRow(s, "nonlinearity, P2(I/I_fs) coefficient", "eps_K_nl2_ppm");
  h += ParamRow(s, "nonlinearity, P3(I/I_fs) coefficient", "eps_K_nl3_ppm");
  h += "</table>\n" + Ieee952Rows(s);
  h += "<div class=\"plot\">" + ScaleFactorPlot(s) + "</div>\n";
  h += "<h2>2. Bias</h2>\n" + std::string(kTableHead) + ParamRow(s, "bias D_F at T_ref", "bias_deg_h") + "</table>\n";
  h += "<h2>3. Input-axis alignment</h2>\n" + std::string(kTableHead);
  h += ParamRow(s, "misalignment theta_x (about IRX)", "theta_x_mrad");
  h += ParamRow(s, "misalignment theta_y (about IRY)", "theta_y_mrad") + "</table>\n";
  h += "<h2>4. Drift and noise (IEEE 952 Annex C)</h2>\n" + std::string(kTableHead);
  h += NoiseRow(s, "quantization Q", kQ_arcsec);
  h += NoiseRow(s, "angle random walk N", kN_deg_rt_h);
  h += NoiseRow(s, "bias instability B", kB_deg_h);
  h += NoiseRow(s, "rate random walk K", kK_deg_h_rt_h);
  h += NoiseRow(s, "rate ramp R", kR_deg_h2);
  h += NoiseRow(s, "Gauss-Markov sigma", kMarkovSigma_deg_h);
  h += NoiseRow(s, "Gauss-Markov correlation time", kMarkovTau_s) + "</table>\n";
  h += "<div class=\"plot\">" + AllanPlot(s, table ? &*table : nullptr) + "</div>\n";
  h += "<h2>5. Environmental sensitivities</h2>\n" + std::string(kTableHead);
  h += ParamRow(s, "bias temperature sensitivity", "bias_T1_deg_h_per_C");
  h += ParamRow(s, "bias quadratic temperature sensitivity", "bias_T2_deg_h_per_C2");
  h += ParamRow(s, "bias temperature-rate sensitivity", "bias_Tdot_deg_h_per_C_min");
  h += ParamRow(s, "scale-factor temperature sensitivity", "eps_K_T1_ppm_per_C") + "</table>\n";
  h += "<div class=\"plot\">" + BiasPlot(s) + "</div>\n";
  h += "<h2>Provenance</h2>\n<ul>\n";
  const std::vector<ProvenanceEntry> prov = ProvenanceEntries(s);
  for (const auto& e : prov)
    h += e.is_data ? "<li>data <code>" + XmlEscape(e.file) + "</code>, SHA-256 <code>" + e.sha256 + "</code></li>\n"
                   : "<li>" + XmlEscape(e.key) + ": " + XmlEscape(e.text) + "</li>\n";
  if (prov.empty()) h += "<li>no provenance recorded (a nominal or hand-written spec)</li>\n";
  h += "</ul>\n</body></html>\n";
  return h;
}

}  // namespace gyrocal
