// The spec sheet in the layout of the IEEE 952 specification format: scale
// factor, bias, input-axis alignment, drift and noise, environmental
// sensitivities; every value with its 1-sigma and unit, and three inline SVG
// plots. One self-contained HTML file (no scripts, no external resources).
#include "report/spec_sheet.h"

#include "calib/calibration.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/error.h"
#include "calib/triad.h"
#include "io/number.h"
#include "io/spec_io.h"
#include "calib/units.h"
#include "report/rounding.h"
#include "report/svg_plot.h"
#include "report/thermal_plots.h"
#include "calib/model.h"
#include "calib/noise.h"

namespace gyrocal {

namespace {

// The value and its 1-sigma, rounded to the sigma.
std::string Cell(const Estimate& e) {
  if (e.undetermined && e.note.rfind("not tested", 0) == 0)
    return "<td colspan=\"2\" class=\"und\">" + XmlEscape(e.note) + "</td>";
  if (e.undetermined)
    return "<td colspan=\"2\" class=\"und\">undetermined: the tests did not determine it" +
           (e.upper_bound ? "; at most " + UpperBoundText(*e.upper_bound) : std::string()) +
           (e.held_from == "nominal" ? "; held at the nominal's " + FormatDouble(e.value) + ", not measured"
                                     : std::string()) +
           "</td>";
  if (e.not_significant)
    return "<td colspan=\"2\" class=\"und\">not shown by the data: |value| &lt; " + UpperBoundText(e.bound_95) +
           " (95%); the model holds it at " + FormatDouble(e.value) + "</td>";
  const Rounded r = RoundToSigma(e.value, e.sigma);
  return "<td class=\"num\">" + r.value + "</td><td class=\"num\">" +
         (e.fixed             ? std::string("fixed (not estimated)")
          : r.sigma.empty() ? std::string("nominal (no sigma)")
                            : "&plusmn; " + r.sigma) +
         "</td>";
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

// Which way eps_K goes, in words, under its row.
std::string EpsKWordsRow(const Spec& s) {
  const Estimate& e = s.Param("eps_K_ppm");
  if (e.undetermined) return "";
  const Ieee952Figure* k = s.ieee952 && s.ieee952->scale_factor_instrument ? &*s.ieee952->scale_factor_instrument : nullptr;
  const std::string in_unit =
      k ? "; K = " + RoundToSigma(k->value, k->sigma).value + (k->sigma ? " &plusmn; " + RoundToSigma(k->value, k->sigma).sigma : "") +
              " " + XmlEscape(k->unit) + " about IRA"
        : "";
  return "<tr><td colspan=\"5\"><small>eps_K = " + RoundToSigma(e.value, e.sigma).value + " ppm (" +
         ScaleFactorErrorWords(e.value, e.sigma) + ")" + in_unit + "</small></td></tr>\n";
}

std::string ScaleFactorPlot(const Spec& spec) {
  SvgChart c;
  c.title = "Scale-factor residuals of the rate-table stations";
  c.x_label = "table rate [deg/s]";
  c.y_label = "residual / input [ppm]";
  SvgSeries s;
  s.label = "station, 1-sigma";
  for (const StationFitRow& st : FittedStations(spec)) {
    if (!st.rate_table || st.reference_rate_deg_h == 0) continue;
    const double to_ppm = 1e6 / std::abs(st.reference_rate_deg_h), sigma = StationSigma_deg_h(st);
    s.x.push_back(st.table_rate_deg_s);
    s.y.push_back(st.residual_deg_h * to_ppm);
    s.y_lo.push_back((st.residual_deg_h - sigma) * to_ppm);
    s.y_hi.push_back((st.residual_deg_h + sigma) * to_ppm);
  }
  c.series.push_back(s);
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

// A figure's row: value and 1-sigma rounded to it, or, for a maximum, its
// noise floor and whether it rises above it; then what it means.
std::string Ieee952Row(const std::string& name, const Ieee952Figure& e) {
  if (e.undetermined)
    return std::string("<tr><td>") + name + "</td><td colspan=\"3\" class=\"und\">undetermined: " +
           XmlEscape(e.why) + "</td></tr>\n";
  const Rounded r = RoundToSigma(e.value, e.sigma ? e.sigma : e.noise_floor);
  std::string uncertainty = "-";
  if (e.sigma) uncertainty = "&plusmn; " + r.sigma;
  if (e.noise_floor)
    uncertainty = "noise floor " + RoundToSigma(*e.noise_floor, e.noise_floor).value +
                  (e.WithinNoise() ? "<br><span class=\"flag\">not above its noise floor</span>" : "");
  return std::string("<tr><td>") + name + "</td><td class=\"num\">" + r.value + "</td><td class=\"num\">" +
         uncertainty + "</td><td>" + XmlEscape(e.note.empty() ? e.unit : e.note) + "</td></tr>\n";
}

// eps_K is about IA, the line's error about IRA: the cos loss between them.
std::string CosLossLine(const Spec& spec, const Ieee952Section& f) {
  const Estimate& eps = spec.Param("eps_K_ppm");
  if (!f.cos_loss_ppm || eps.undetermined)
    return "<p>The scale-factor error about IRA includes the cos loss of the misalignment, which these tests did "
           "not determine; eps_K_ppm above is about IA.</p>\n";
  char b[1024];
  std::snprintf(b, sizeof b,
                "<p>Two scale-factor errors, two axes: eps_K = %s ppm is about the input axis IA; the line's error, "
                "%s ppm, is about the nominal axis IRA. IA is %s mrad off IRA, so the input about IRA is cos(theta) "
                "smaller than about IA: a cos loss of %s ppm. The two figures are separate estimates: they differ "
                "by the cos loss and by their own noise.</p>\n",
                RoundToSigma(eps.value, eps.sigma).value.c_str(),
                RoundToSigma(f.scale_factor_error_ppm.value, f.scale_factor_error_ppm.sigma).value.c_str(),
                MessageNumber(std::round(f.theta_mrad.value_or(0) * 100) / 100).c_str(),
                RoundToSigma(*f.cos_loss_ppm, f.scale_factor_error_ppm.sigma).value.c_str());
  return b;
}

std::string Ieee952Rows(const Spec& spec) {
  if (!spec.ieee952) return "<p>No rate-table figures in this spec (not a fitted spec).</p>\n";
  const Ieee952Section& f = *spec.ieee952;
  if (f.undetermined) return "<p>IEEE 952 scale-factor figures: undetermined (" + XmlEscape(f.why) + ").</p>\n";
  return "<table><tr><th>IEEE 952 figure</th><th>value</th><th>uncertainty</th><th>what it is</th></tr>\n" +
         Ieee952Row("scale factor K", f.scale_factor) +
         (f.scale_factor_instrument ? Ieee952Row("scale factor K, " + XmlEscape(f.scale_factor_instrument->unit),
                                                 *f.scale_factor_instrument)
                                    : std::string()) +
         Ieee952Row("scale-factor error about IRA, ppm", f.scale_factor_error_ppm) +
         Ieee952Row("scale-factor nonlinearity, ppm (one line)", f.nonlinearity_ppm) +
         Ieee952Row("scale-factor nonlinearity, ppm (a line per sign)", f.nonlinearity_separate_ppm) +
         Ieee952Row("scale-factor asymmetry, ppm", f.asymmetry_ppm) + "</table>\n" + CosLossLine(spec, f) +
         "<p>Nonlinearity is a maximum over the stations, so noise alone makes it positive: its noise floor is the "
         "largest station-mean 1-sigma relative to that station's output, and a figure under three floors shows no "
         "more than the noise. The one-line figure (IEEE 952) counts an asymmetry as nonlinearity; the per-sign "
         "figure takes it out.</p>\n";
}

// The gyro, the test and the fit, above the tables.
std::string Identity(const Spec& s) {
  const auto cell = [](const std::string& v, const char* none) { return v.empty() ? std::string(none) : XmlEscape(v); };
  std::string h = "<table class=\"id\">\n";
  h += "<tr><th>model</th><td>" + cell(s.gyro_model, "not given") + "</td></tr>\n";
  h += "<tr><th>serial number</th><td>" + cell(s.gyro_serial, "not given") + "</td></tr>\n";
  const ProvenanceSection* p = s.provenance ? &*s.provenance : nullptr;
  h += "<tr><th>test date</th><td>" +
       (p && !p->test_date.empty() ? XmlEscape(p->test_date) + " (" + XmlEscape(p->test_date_source) + ")"
                                   : std::string("not given")) +
       "</td></tr>\n";
  if (p) h += "<tr><th>fitted</th><td>" + XmlEscape(p->time_utc) + ", gyrocal " + XmlEscape(p->gyrocal_version) + "</td></tr>\n";
  const RunFitSummary* run = s.fit ? s.fit->First() : nullptr;
  if (run && run->Chi2PerDof()) {
    char b[64];
    std::snprintf(b, sizeof b, "%.2f (%d residuals, %d parameters)", *run->Chi2PerDof(), run->residuals,
                  run->parameters_estimated);
    h += "<tr><th>fit quality</th><td>chi<sup>2</sup>/dof = " + std::string(b) + "; noise model: " +
         XmlEscape(run->noise_model) + (run->sigma_scale > 1 ? "; sigmas inflated by sqrt(chi2/dof)" : "") +
         "</td></tr>\n";
  }
  return h + "</table>\n";
}

// The lab's own logs a data file was imported from, and how they were read.
std::string ImportedFrom(const ImportRecord& r) {
  std::string h = "<br>imported from";
  for (const auto& f : r.raw)
    h += " <code>" + XmlEscape(f.file) + "</code> (" + std::to_string(f.rows) + " rows, SHA-256 <code>" + XmlEscape(f.sha256) +
         "</code>)";
  h += "; columns <code>" + XmlEscape(r.columns) + "</code>; " + XmlEscape(r.syntax);
  if (r.output_scale)
    h += "; output scaled by the nominal " + MessageNumber(*r.output_scale) + " " + XmlEscape(r.output_scale_unit) +
         (r.output_zero != 0 ? ", zero " + MessageNumber(r.output_zero) : std::string());
  return h;
}

// What the numbers rest on: plan, data files with their SHA-256, nominal,
// version and dates (not the command line, which may name internal files).
std::string ProvenanceList(const Spec& s) {
  if (!s.provenance) return "<ul><li>no provenance recorded (a nominal or hand-written spec)</li></ul>\n";
  const ProvenanceSection& p = *s.provenance;
  std::string h = "<ul>\n<li>test plan <code>" + XmlEscape(p.plan) + "</code></li>\n";
  for (const auto& d : p.data)
    h += "<li>data <code>" + XmlEscape(d.file) + "</code>, " + std::to_string(d.rows) + " rows, SHA-256 <code>" +
         XmlEscape(d.sha256) + "</code>" + (d.imported ? ImportedFrom(*d.imported) : std::string()) + "</li>\n";
  if (!p.nominal.empty()) h += "<li>nominal spec <code>" + XmlEscape(p.nominal) + "</code></li>\n";
  h += "<li>gyrocal " + XmlEscape(p.gyrocal_version) + ", fitted " + XmlEscape(p.time_utc) + "</li>\n";
  h += "<li>test date: " + (p.test_date.empty() ? std::string("not given") : XmlEscape(p.test_date)) + "</li>\n";
  return h + "</ul>\n";
}

// The fit's warnings, where a reader sees them first: a result that rests
// on faulty data says so at the top.
std::string WarningBox(const Spec& s) {
  std::string items;
  for (const std::string& w : SpecWarnings(s)) items += "<li>" + XmlEscape(w) + "</li>\n";
  if (items.empty()) return "";
  return "<div class=\"warn\"><p class=\"flag\">Warnings: these results rest on data the fit found faulty, or on a "
         "model that misses its data</p>\n<ul>\n" + items + "</ul></div>\n";
}

// The equipment's share of each sigma (the spec's uncertainty_budget), as
// a table: type A, each equipment term, combined.
std::string BudgetTableOf(const Spec& s) {
  for (const auto& [key, text] : s.extra) {
    if (key != "uncertainty_budget") continue;
    const auto doc = nlohmann::ordered_json::parse(text, nullptr, false);
    if (doc.is_discarded() || !doc.contains("parameters")) return "";
    std::string h = "<h2>Uncertainty budget</h2>\n<p>1-sigma shares: type A from the data, type B from each "
                    "uncertainty of the test equipment (the plan's <code>equipment</code>, propagated through the "
                    "fit), combined as the root sum of squares. The sigmas above are the combined ones.</p>\n<table>";
    // The columns are every row's terms, in their first row's order: a row
    // without a term (thermal_lag_s has its type A alone) shows a dash.
    std::vector<std::string> terms;
    for (const auto& [param, row] : doc["parameters"].items())
      for (const auto& [term, v] : row.items())
        if (std::find(terms.begin(), terms.end(), term) == terms.end()) terms.push_back(term);
    h += "<tr><th>parameter</th>";
    for (const std::string& term : terms) h += "<th>" + XmlEscape(term) + "</th>";
    h += "</tr>\n";
    for (const auto& [param, row] : doc["parameters"].items()) {
      h += "<tr><td><code>" + XmlEscape(param) + "</code></td>";
      for (const std::string& term : terms)
        h += "<td class=\"num\">" + (row.contains(term) ? UpperBoundText(row[term].get<double>()) : "&ndash;") +
             "</td>";
      h += "</tr>\n";
    }
    return h + "</table>\n";
  }
  return "";
}

// The test conditions the spec rests on (its test_conditions section).
std::string TestConditionsOf(const Spec& s) {
  for (const auto& [key, text] : s.extra) {
    if (key != "test_conditions") continue;
    const auto c = nlohmann::ordered_json::parse(text, nullptr, false);
    if (c.is_discarded()) return "";
    const auto list = [](const nlohmann::ordered_json& v, const char* unit) {
      std::string out;
      for (const auto& x : v) out += (out.empty() ? "" : ", ") + FormatDouble(x.get<double>());
      return out + " " + unit;
    };
    std::string h = "<h2>Test conditions</h2>\n<table class=\"id\">\n";
    h += "<tr><th>site latitude</th><td>" + FormatDouble(c.value("site_latitude_deg", 0.0)) + " deg</td></tr>\n";
    h += "<tr><th>sample rate</th><td>" + FormatDouble(c.value("sample_rate_hz", 0.0)) + " Hz</td></tr>\n";
    // value(), not [] (a missing key of a const tree is undefined behaviour).
    const auto none = nlohmann::ordered_json::array();
    h += "<tr><th>table rates</th><td>" + list(c.value("table_rates_deg_s", none), "deg/s") + "</td></tr>\n";
    h += "<tr><th>temperatures</th><td>" + list(c.value("temperatures_C", none), "degC") + "</td></tr>\n";
    h += "<tr><th>duration</th><td>" + FormatDouble(c.value("duration_s", 0.0)) + " s in " +
         std::to_string(c.value("stations", 0)) + " stations; static drift (Allan) " +
         FormatDouble(c.value("allan_station_s", 0.0)) + " s</td></tr>\n";
    const auto equipment = c.value("equipment", nlohmann::ordered_json());
    h += "<tr><th>equipment (1-sigma)</th><td>" +
         XmlEscape(equipment.is_string() ? equipment.get<std::string>() : equipment.dump()) + "</td></tr>\n";
    return h + "</table>\n";
  }
  return "";
}

// A free section of a hand-written spec may hold any kind of value where the
// sheet reads a number or a table: the reader's kind of error, naming it.
template <typename F>
std::string FromSection(const char* section, const std::string& spec_path, F&& f) {
  try {
    return f();
  } catch (const nlohmann::json::exception& e) {
    throw Error(spec_path, 0, std::string("section '") + section + "': a value of the wrong kind (" + e.what() + ")");
  }
}

std::string TestConditions(const Spec& s, const std::string& spec_path) {
  return FromSection("test_conditions", spec_path, [&] { return TestConditionsOf(s); });
}

std::string BudgetTable(const Spec& s, const std::string& spec_path) {
  return FromSection("uncertainty_budget", spec_path, [&] { return BudgetTableOf(s); });
}

// Every note of the fit on its data (faults, clips, exclusions, the sign
// check), then the changes made to the data.
std::string DataNotes(const Spec& s) {
  if (!s.fit || (s.fit->notes.empty() && (!s.provenance || s.provenance->data_edits.empty()))) return "";
  std::string h = "<h2>Notes on the data</h2>\n<ul>\n";
  for (const std::string& n : s.fit->notes) h += "<li>" + XmlEscape(n) + "</li>\n";
  if (s.provenance)
    for (const std::string& e : s.provenance->data_edits) h += "<li>data edited: " + XmlEscape(e) + "</li>\n";
  return h + "</ul>\n";
}


std::string GyroName(const std::string& model, const std::string& serial) {
  if (model.empty() && serial.empty()) return "model and serial not given";
  return model + (serial.empty() ? "" : " s/n " + serial);
}

std::string HtmlHead(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + XmlEscape(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:2em auto;max-width:60em;color:#222}\n"
         "h1{border-bottom:2px solid #1f3a93;padding-bottom:.2em} h2{color:#1f3a93;margin-top:1.6em}\n"
         "table{border-collapse:collapse;margin:.5em 0} td,th{border:1px solid #bbb;padding:.25em .6em}\n"
         "th{background:#eef1f8;text-align:left} td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
         "td.und{color:#a0522d;font-style:italic} .plot{margin:1em 0} code{font-size:90%}\n"
         "td.num{white-space:nowrap} .flag{color:#a0522d;font-weight:bold} table.id th{width:10em}\n"
         ".warn{border:2px solid #a0522d;padding:0 1em;margin:1em 0}\n"
         "</style></head><body>\n";
}

// The g-sensitivity rows of a gyro (IEEE 1431), named by `keys`.
std::string GRows(const Spec& s, const ParamKeys& keys) {
  std::string rows;
  for (int k = kFirstGParam; k < static_cast<int>(kParams.size()); ++k)
    if (!TermAbsent(k, s.parameters[k])) {
      const std::string key = keys.KeyOf(k);
      rows += Row("g-sensitivity " + key.substr(0, key.find("_deg")), s.parameters[k], kParams[k].unit, key.c_str());
    }
  return rows;
}

}  // namespace

std::string SpecSheetHtml(const Spec& s, const std::string& spec_path, const AllanTable* table) {
  const std::string name = GyroName(s.gyro_model, s.gyro_serial);
  std::string h = HtmlHead("Spec sheet: " + name);
  h += "<h1>Single-axis FOG specification: " + XmlEscape(name) + "</h1>\n";
  h += "<p>Regenerated by gyrocal from <code>" + XmlEscape(spec_path) +
       "</code>, in the layout of the IEEE Std 952-1997 specification format. Model: "
       "w_out = (I + E + D) / (1 + 1e-6 eps_K); reference temperature T_ref = " +
       FormatDouble(s.T_ref_C) +
       " degC. 1-sigma uncertainties, every value rounded to its sigma (two digits of sigma). The scale-factor "
       "error is IEEE 952's, input per output (S = S0 (1 + eps_K)): a positive eps_K makes the output smaller.</p>\n" + Identity(s) + WarningBox(s) + TestConditions(s, spec_path);
  h += "<h2>1. Scale factor</h2>\n" + std::string(kTableHead);
  h += ParamRow(s, "scale-factor error eps_K (about IA)", "eps_K_ppm");
  h += EpsKWordsRow(s);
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
  h += ParamRow(s, "scale-factor temperature sensitivity", "eps_K_T1_ppm_per_C");
  if (s.thermal_lag)
    h += Row("thermal lag behind the chamber (first order)", *s.thermal_lag, kThermalLag.unit, kThermalLag.key);
  h += "</table>\n";
  h += FromSection("thermal_hysteresis", spec_path, [&] { return ThermalHysteresisHtml(s); });
  h += "<div class=\"plot\">" + BiasTemperaturePlot(s) + "</div>\n";
  h += "<div class=\"plot\">" + ScaleFactorTemperaturePlot(s) + "</div>\n";
  h += "<div class=\"plot\">" + ResidualTemperaturePlot(s) + "</div>\n";
  h += "<div class=\"plot\">" + ResidualTemperatureRatePlot(s) + "</div>\n";
  const std::string g_rows = GRows(s, ParamKeys{});
  if (!g_rows.empty()) h += "<h2>6. g-sensitivity (IEEE 1431)</h2>\n" + std::string(kTableHead) + g_rows + "</table>\n";
  h += BudgetTable(s, spec_path);
  h += DataNotes(s);
  h += "<h2>Provenance</h2>\n" + ProvenanceList(s) + "</body></html>\n";
  return h;
}

namespace {

std::string TriadTermsHtml(const TriadSpec& t) {
  std::string h = "<h2>The triad</h2>\n<p>The angles between the fitted input axes (independent of the frame) and the "
                  "linear model, output per input in unit axes (row i: gyro i's input axis over 1 + eps_K).</p>\n";
  h += std::string(kTableHead);
  const char* pairs[] = {"xy", "xz", "yz"};
  for (int p = 0; p < 3; ++p)
    h += Row(std::string("inter-axis angle ") + pairs[p], t.inter_axis_angles_deg[p], "deg",
             (std::string("inter_axis_angles_deg.") + pairs[p]).c_str());
  h += "</table>\n<table><tr><th></th><th>X</th><th>Y</th><th>Z</th></tr>\n";
  for (int i = 0; i < 3; ++i) {
    h += std::string("<tr><th>gyro ") + kTriadAxisNames[i] + "</th>";
    for (int j = 0; j < 3; ++j) {
      char cell[32];
      std::snprintf(cell, sizeof cell, "%.9f", t.scale_misalignment(i, j));
      h += std::string("<td class=\"num\">") + cell + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

std::string TriadAxisHtml(const TriadSpec& t, int i, const AllanTable* table) {
  const Spec& s = t.axes[i];
  const ParamKeys keys{i};
  std::string h = std::string("<h2>Gyro ") + kTriadAxisNames[i] + " (input axis " + kUnitAxisNames[i] + ")</h2>\n";
  h += std::string(kTableHead);
  h += Row("scale-factor error eps_K", s.Param("eps_K_ppm"), "ppm", "eps_K_ppm");
  h += EpsKWordsRow(s);
  for (const char* k : {"eps_K_asym_ppm", "eps_K_nl2_ppm", "eps_K_nl3_ppm", "bias_deg_h"}) h += ParamRow(s, k, k);
  const std::array<Estimate, 2> ia = IaEstimates(s);
  for (int r = 0; r < 2; ++r) {
    const std::string k = keys.KeyOf(ParamIndex(r == 0 ? "theta_y_mrad" : "theta_x_mrad"));
    h += Row("input axis towards " + k.substr(3, 1) + " (1e3 a . e)", ia[r], "mrad", k.c_str());
  }
  h += GRows(s, keys);
  for (const char* k : {"bias_T1_deg_h_per_C", "bias_T2_deg_h_per_C2", "bias_Tdot_deg_h_per_C_min", "eps_K_T1_ppm_per_C"})
    h += ParamRow(s, k, k);
  h += NoiseRow(s, "angle random walk N", kN_deg_rt_h) + NoiseRow(s, "bias instability B", kB_deg_h) +
       NoiseRow(s, "rate random walk K", kK_deg_h_rt_h) + "</table>\n";
  h += WarningBox(s);
  // Both scale-factor errors, and which a limit judges (accept judged the
  // figure about IRA while only eps_K about IA was shown).
  const std::string g = kTriadAxisNames[i];
  h += Ieee952Rows(s) + "<p>A limit on <code>" + g + ".eps_K_ppm</code> judges eps_K (about the input axis IA); " +
       "one on <code>" + g + ".scale_factor_error_ppm</code> judges the IEEE 952 figure above (about the nominal " +
       "axis, cos loss included).</p>\n";
  return h + "<div class=\"plot\">" + AllanPlot(s, table) + "</div>\n";
}

// An IMU's accelerometer triad (the spec's accelerometer section): each
// axis's parameters as the file names them, with their units.
std::string AccelerometerHtml(const std::string& section_json) {
  const nlohmann::json acc = nlohmann::json::parse(section_json);
  if (!acc.contains("axes") || !acc["axes"].is_object()) return "";
  std::string h = "<h2>The accelerometer triad</h2>\n<p>Each accelerometer's parameters as the spec's "
                  "<code>accelerometer</code> section holds them: scale factor in counts per m/s^2 and its error "
                  "against the nominal, bias in counts and in m/s^2, input-axis angles, white-noise density. "
                  "<code>bias_m_s2</code> is referred to the input, b_raw / k with k the fitted scale factor; "
                  "the Kalibr export writes the output-referred b_raw / k0 (k0 the nominal), which differs from it "
                  "by the scale-factor error.</p>\n" + std::string(kTableHead);
  const auto unit_of = [](const std::string& key, const nlohmann::json& e) -> std::string {
    if (e.contains("unit") && e["unit"].is_string()) return e["unit"].get<std::string>();
    for (const auto& [suffix, unit] : {std::pair<const char*, const char*>{"_m_s2_rt_hz", "m/s^2/sqrt(Hz)"},
                                       {"_m_s2", "m/s^2"}, {"_ppm", "ppm"}, {"_mrad", "mrad"}})
      if (key.size() > std::strlen(suffix) && key.compare(key.size() - std::strlen(suffix), std::string::npos, suffix) == 0)
        return unit;
    return "";
  };
  for (const auto& [axis, body] : acc["axes"].items()) {
    if (!body.contains("parameters") || !body["parameters"].is_object()) continue;
    for (const auto& [key, e] : body["parameters"].items()) {
      if (!e.is_object() || !e.contains("value") || !e["value"].is_number()) continue;
      Estimate est;
      est.value = e["value"].get<double>();
      if (e.contains("sigma") && e["sigma"].is_number()) est.sigma = e["sigma"].get<double>();
      const std::string name = axis + "." + key;
      h += Row(XmlEscape("accelerometer " + name), est, XmlEscape(unit_of(key, e)).c_str(), XmlEscape(name).c_str());
    }
  }
  return h + "</table>\n";
}

// What each sign means, so that a reader compensating by hand cannot turn one.
std::string TriadSignsHtml() {
  return "<h2>Sign conventions</h2>\n<ul>\n"
         "<li>Rates are positive counter-clockwise about each gyro's input axis (right-hand rule); gyro x reads "
         "+w for a turn about +X.</li>\n"
         "<li>Output = (input + bias + drift terms) / (1 + 1e-6 eps_K): a positive bias makes the output larger than "
         "the input, a positive eps_K makes it smaller (IEEE 952 eq. 1).</li>\n"
         "<li>A g-term g_j is the bias per g of specific force along case axis j, in deg/h/g: a unit at rest feels "
         "+1 g along the local up, so gyro z with Z up reads its g_Z added to its bias.</li>\n"
         "<li>The input-axis angles are towards the other two unit axes, in mrad (1e3 a . e): a positive angle "
         "tilts the input axis towards the named axis.</li>\n</ul>\n";
}

}  // namespace

std::string TriadSheetHtml(const TriadSpec& t, const std::string& spec_path, const std::vector<AllanTable>& tables) {
  const std::string name = GyroName(t.gyro_model, t.gyro_serial);
  std::string h = HtmlHead("Spec sheet: " + name);
  h += "<h1>Gyro triad specification: " + XmlEscape(name) + "</h1>\n";
  h += "<p>Regenerated by gyrocal from <code>" + XmlEscape(spec_path) +
       "</code>. Three gyros x, y, z, nominally along the unit's X, Y, Z; each gyro's model is IEEE 952's with "
       "the g-terms of IEEE 1431; T_ref = " + FormatDouble(t.T_ref_C) +
       " degC. 1-sigma uncertainties, every value rounded to its sigma.</p>\n";
  h += TriadTermsHtml(t) + TriadSignsHtml();
  for (int i = 0; i < kTriadAxes; ++i)
    h += TriadAxisHtml(t, i, tables.size() == static_cast<size_t>(kTriadAxes) ? &tables[i] : nullptr);
  for (const auto& [key, text] : t.extra)
    if (key == "accelerometer") h += AccelerometerHtml(text);
  h += "<h2>Provenance</h2>\n" + ProvenanceList(t.axes[0]) + "</body></html>\n";
  return h;
}

std::string SheetHtml(const Calibration& c, const std::vector<AllanTable>& tables) {
  const size_t want = static_cast<size_t>(c.Gyros());
  if (!tables.empty() && tables.size() != want)
    throw Error("--allan: " + std::to_string(tables.size()) + (tables.size() == 1 ? " Allan table" : " Allan tables") + " for " +
                (want == 3 ? "a triad's spec: give three, gyro x, y, z in that order" : "one gyro's spec: give one") +
                "; nothing written");
  return c.sensor == Sensor::kSingle ? SpecSheetHtml(c.gyro, c.path, tables.empty() ? nullptr : &tables[0])
                                     : TriadSheetHtml(c.triad, c.path, tables);
}

}  // namespace gyrocal
