// budget_helpers.h: a parameter's shares in a spec's uncertainty budget.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "calib/spec.h"

namespace gyrocal::testing {

// The spec's uncertainty_budget section (null when it has none).
inline nlohmann::json UncertaintyBudget(const Spec& s) {
  for (const auto& [key, value] : s.extra)
    if (key == "uncertainty_budget") return nlohmann::json::parse(value)["parameters"];
  return nullptr;
}

// A parameter's type A sigma (the data's own): the budget's where the spec
// has one, else its sigma.
inline double TypeASigma(const Spec& s, const std::string& key) {
  const nlohmann::json b = UncertaintyBudget(s);
  if (!b.is_null() && b.contains(key)) return b[key]["type_a"].get<double>();
  return s.Param(key).sigma.value_or(0.0);
}

}  // namespace gyrocal::testing
