#include "report/plan_check_table.h"

#include <nlohmann/json.hpp>

#include <cstdio>

#include "calib/triad.h"
#include "report/escape.h"

namespace gyrocal {

namespace {

std::string KeyOf(size_t k, int triad_axis) { return ParamKeys{triad_axis}.KeyOf(static_cast<int>(k)); }

std::string FormatG(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

nlohmann::ordered_json ParameterJson(const PlanCheck& check, size_t k) {
  if (check.fixed[k]) return {{"fixed", true}};
  if (!check.sigma_all_terms[k]) return {{"undetermined", true}};
  nlohmann::ordered_json p = nlohmann::ordered_json::object();
  if (check.sigma[k])
    p["sigma"] = *check.sigma[k];
  else
    p["sigma"] = nullptr;  // not in the model a fit uses when the gyro shows no optional term
  p["sigma_all_terms"] = *check.sigma_all_terms[k];
  return p;
}


// What the plan's allan station would give of each noise term.
std::string NoiseLines(const PlanCheck& check) {
  if (!check.noise) return "noise: no allan station, so no noise term from the Allan deviation\n";
  // The station's id, from the plan, is spliced in whole (a fixed buffer
  // would cut a long one, and the line's end with it).
  const std::string station = PlainText(check.noise_station);
  std::string out;
  for (int k = 0; k < kNoiseSize; ++k) {
    const Estimate& e = (*check.noise)[k];
    char value[120], tail[120];
    if (!e.undetermined && e.sigma) {
      std::snprintf(value, sizeof value, "noise: %s = %.4g +/- %.2g %s", kNoise[k].key, e.value, *e.sigma, kNoise[k].unit);
      std::snprintf(tail, sizeof tail, " (%.2g%%)\n", e.value != 0 ? 100 * *e.sigma / e.value : 0.0);
      out += value + (" from station " + station) + tail;
    } else if (e.upper_bound) {
      std::snprintf(tail, sizeof tail, "; bounded by %.2g %s\n", *e.upper_bound, kNoise[k].unit);
      out += "noise: " + std::string(kNoise[k].key) + " not shown by station " + station + tail;
    }
  }
  return out + "noise: from one simulated run of station " + station +
         " at the spec's noise terms, analysed as fit analyses it\n";
}

std::string EquipmentLine(const PlanCheck& check) {
  if (check.equipment.empty()) return "";
  std::string names;
  for (const BudgetTerm& t : check.equipment) names += (names.empty() ? "" : ", ") + PlainText(t.name) + " " + FormatG(t.u);
  return "+ equipment: the combined 1-sigma with the shares of the plan's equipment and of the terms a fit holds "
         "without knowing them (type B): " + names + "\n";
}

}  // namespace

std::string PlanCheckTable(const PlanCheck& check, int triad_axis) {
  char line[200];
  const bool equipment = !check.equipment.empty();
  std::snprintf(line, sizeof line, "%-27s %14s %16s%s  %s\n", "parameter", "1-sigma", "1-sigma all terms",
                equipment ? "      + equipment" : "", "unit");
  std::string out = line, undetermined, fixed;
  for (size_t k = 0; k < kParams.size(); ++k) {
    if (check.off[k]) continue;
    const std::string key = KeyOf(k, triad_axis);
    if (check.fixed[k]) fixed += std::string(fixed.empty() ? "" : ", ") + key;
    if (check.fixed[k] || !check.sigma_all_terms[k]) {
      if (!check.fixed[k]) undetermined += std::string(undetermined.empty() ? "" : ", ") + key;
      continue;
    }
    const std::string sigma = check.sigma[k] ? FormatG(*check.sigma[k]) : std::string("(optional)");
    const std::string combined =
        !equipment ? "" : check.sigma_combined[k] ? " " + std::string(16 - std::min<size_t>(16, FormatG(*check.sigma_combined[k]).size()), ' ') + FormatG(*check.sigma_combined[k]) : std::string(17, ' ');
    std::snprintf(line, sizeof line, "%-27s %14s %16s%s  %s\n", key.c_str(), sigma.c_str(),
                  FormatG(*check.sigma_all_terms[k]).c_str(), combined.c_str(), kParams[k].unit);
    out += line;
  }
  out += "1-sigma: the core terms, the --free ones and those non-zero in the spec; all terms: every term the plan "
         "determines; both with the spec's noise terms as the noise model (as fit --nominal; a fit without one adds "
         "the flicker its residuals allow, up to what the allan station bounds)\n";
  if (check.thermal_lag_sigma_s) {
    std::snprintf(line, sizeof line, "%-27s %14s %16s  %s\n", kThermalLag.key, FormatG(*check.thermal_lag_sigma_s).c_str(),
                  "", kThermalLag.unit);
    out += line;
    out += "thermal_lag_s: the log's temp_C is the chamber's (temperature.source): the lag is fitted with the terms, "
           "and the 1-sigma column is joint with it\n";
  }
  if (!fixed.empty()) out += "held (--fix): " + fixed + "\n";
  if (!undetermined.empty()) out += "undetermined by this plan: " + undetermined + "\n";
  out += EquipmentLine(check);
  if (triad_axis < 0) out += NoiseLines(check);
  for (const std::string& line : check.noise_reach) out += "noise: " + PlainText(line) + "\n";
  return out;
}


std::string PlanCheckJson(const PlanCheck& check, const std::string& plan_path, const std::string& spec_path,
                          int triad_axis) {
  return JsonText(PlanCheckJsonObject(check, plan_path, spec_path, triad_axis));
}

std::string TriadPlanCheckJson(const std::vector<PlanCheck>& gyros, const std::string& plan_path,
                               const std::string& spec_path) {
  nlohmann::ordered_json j;
  for (size_t i = 0; i < gyros.size(); ++i)
    j[kTriadAxisNames[i]] = PlanCheckJsonObject(gyros[i], plan_path, spec_path, static_cast<int>(i));
  return JsonText(j);
}

nlohmann::ordered_json PlanCheckJsonObject(const PlanCheck& check, const std::string& plan_path,
                                           const std::string& spec_path, int triad_axis) {
  nlohmann::ordered_json j;
  j["plan"] = plan_path;
  j["spec"] = spec_path;
  j["bins"] = check.bins;
  auto& p = j["parameters"] = nlohmann::ordered_json::object();
  for (size_t k = 0; k < kParams.size(); ++k)
    if (!check.off[k]) p[KeyOf(k, triad_axis)] = ParameterJson(check, k);
  if (check.thermal_lag_sigma_s) j["thermal_lag_s"] = {{"sigma", *check.thermal_lag_sigma_s}};
  if (!check.equipment.empty()) {
    auto& e = j["equipment"] = nlohmann::ordered_json::object();
    for (size_t k = 0; k < kParams.size(); ++k) {
      if (!check.sigma_combined[k]) continue;
      nlohmann::ordered_json row = {{"type_a", *check.sigma[k]}};
      for (const BudgetTerm& t : check.equipment) row[t.name] = std::abs(t.shift[k]);
      row["combined"] = *check.sigma_combined[k];
      e[KeyOf(k, triad_axis)] = row;
    }
  }
  if (check.noise) {
    auto& n = j["noise"] = nlohmann::ordered_json::object();
    n["station"] = check.noise_station;
    for (int k = 0; k < kNoiseSize; ++k) {
      const Estimate& e = (*check.noise)[k];
      if (!e.undetermined && e.sigma) n[kNoise[k].key] = {{"value", e.value}, {"sigma", *e.sigma}};
      else if (e.upper_bound) n[kNoise[k].key] = {{"undetermined", true}, {"upper_bound", *e.upper_bound}};
    }
  }
  j["noise_reach"] = check.noise_reach;
  return j;
}

}  // namespace gyrocal
