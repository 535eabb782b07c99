// warning_kinds.h: the fit's warnings sorted into kinds by the words of
// their text, so that the benchmarks counting them (warning_rates,
// triad_honesty) count the same kinds.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace gyrocal::bench {

// Each warning's kind, from the words of its text.
inline std::string KindOf(const std::string& w) {
  static const std::pair<const char*, const char*> kinds[] = {
      {"the noise model misses the data", "allan: model misses taus"},
      {"robust sigmas (MAD", "allan: outlier samples"},
      {"the model misses the data beyond its noise", "fit: chi2 beyond noise"},
      {"overstates the bins' scatter", "fit: chi2 far below dof"},
      {"weighed by their own scatter", "fit: coloured noise (inflated)"},
      {"a fault there, not noise", "fit: misfit at one station"},
      {"that the bins' own scatter allows", "fit: noise beyond the bins' scatter"},
      {"the data contradict the held", "fit: a held value contradicted"},
      {"the bins' residuals ask for", "fit: flicker or walk beyond Allan"},
      {"the result rests on them", "data: station faults"},
  };
  for (const auto& [words, kind] : kinds)
    if (w.find(words) != std::string::npos) return kind;
  return "other: " + w.substr(0, 70);
}

// The notes that are warnings.
inline std::vector<std::string> Warnings(const std::vector<std::string>& notes) {
  std::vector<std::string> out;
  for (const std::string& n : notes)
    if (n.rfind("WARNING", 0) == 0) out.push_back(n);
  return out;
}

}  // namespace gyrocal::bench
