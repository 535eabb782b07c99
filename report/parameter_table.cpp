#include "report/parameter_table.h"

#include <cstdio>

#include "io/number.h"
#include "report/rounding.h"

namespace gyrocal {

namespace {

std::string NotSignificantLine(const std::string& key, const ParamInfo& p, const Estimate& e) {
  const Rounded r = RoundToSigma(e.tested_value, e.tested_sigma);
  char line[256];
  std::snprintf(line, sizeof line, "  %-25s held at %s; %s +/- %s, |value| < %s %s at 95%%\n", key.c_str(),
                FormatDouble(e.value).c_str(), r.value.c_str(), r.sigma.c_str(), UpperBoundText(e.bound_95).c_str(),
                p.unit);
  return line;
}

}  // namespace

std::string ParameterTable(const Spec& spec, const Spec* reference, const ParamKeys& keys) {
  const auto key = [&](size_t k) { return keys.KeyOf(static_cast<int>(k)); };
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-27s %16s %12s  %-17s", "parameter", "value", "1-sigma", "unit");
  out += line;
  if (reference) out += "       reference  (value-ref)/sigma";
  out += "\n";
  std::string undetermined, held;
  for (size_t k = 0; k < kParams.size(); ++k) {
    const Estimate& e = spec.parameters[k];
    if (TermAbsent(static_cast<int>(k), e)) continue;
    if (e.undetermined) {
      undetermined += std::string(undetermined.empty() ? "" : ", ") + key(k) +
                      (e.held_from == "nominal" ? " (held at the nominal's " + FormatDouble(e.value) + ", not measured)"
                                                : "");
      continue;
    }
    if (e.not_significant) {
      held += NotSignificantLine(key(k), kParams[k], e);
      continue;
    }
    const Rounded r = RoundToSigma(e.value, e.sigma);
    std::snprintf(line, sizeof line, "%-27s %16s %12s  %-17s", key(k).c_str(), r.value.c_str(),
                  e.fixed ? "fixed" : r.sigma.empty() ? "nominal" : r.sigma.c_str(), kParams[k].unit);
    out += line;
    if (reference && e.sigma) {
      const double ref = reference->parameters[k].value;
      std::snprintf(line, sizeof line, " %15.7g %18.2f", ref, (e.value - ref) / *e.sigma);
      out += line;
    }
    out += "\n";
  }
  if (spec.thermal_lag && spec.thermal_lag->undetermined) {
    const Estimate& e = *spec.thermal_lag;
    undetermined += std::string(undetermined.empty() ? "" : ", ") + kThermalLag.key +
                    (e.upper_bound_k2 ? " (lag < " + UpperBoundText(*e.upper_bound_k2) + " s, 95%)" : "");
  } else if (spec.thermal_lag) {
    const Estimate& e = *spec.thermal_lag;
    const Rounded r = RoundToSigma(e.value, e.sigma);
    std::snprintf(line, sizeof line, "%-27s %16s %12s  %-17s", kThermalLag.key, r.value.c_str(),
                  r.sigma.empty() ? "nominal" : r.sigma.c_str(), kThermalLag.unit);
    out += line;
    if (reference && e.sigma) {
      const double ref = reference->ThermalLag_s();
      std::snprintf(line, sizeof line, " %15.7g %18.2f", ref, (e.value - ref) / *e.sigma);
      out += line;
    }
    out += "\n";
  }
  if (!held.empty()) out += "not shown by the data (held; value and sigma from the fit that included it):\n" + held;
  if (!undetermined.empty()) out += "undetermined (no value): " + undetermined + "\n";
  return out;
}

}  // namespace gyrocal
