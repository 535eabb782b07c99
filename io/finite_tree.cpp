#include "io/finite_tree.h"

#include <cmath>

#include "calib/error.h"

namespace gyrocal {
namespace {

// The key path of the first non-finite number, or "" when there is none.
std::string FirstNonFinite(const nlohmann::ordered_json& j, const std::string& where, double* bad) {
  if (j.is_number_float()) {
    const double x = j.get<double>();
    if (std::isfinite(x)) return "";
    *bad = x;
    return where.empty() ? "(the value)" : where;
  }
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string found = FirstNonFinite(it.value(), where.empty() ? it.key() : where + "." + it.key(), bad);
      if (!found.empty()) return found;
    }
  } else if (j.is_array()) {
    for (size_t k = 0; k < j.size(); ++k) {
      const std::string found = FirstNonFinite(j[k], where + "[" + std::to_string(k) + "]", bad);
      if (!found.empty()) return found;
    }
  }
  return "";
}

}  // namespace

void RequireFiniteNumbers(const nlohmann::ordered_json& tree, const std::string& path) {
  double bad = 0;
  const std::string where = FirstNonFinite(tree, "", &bad);
  if (where.empty()) return;
  throw Error(path, 0,
              where + " is " + (std::isnan(bad) ? "nan" : bad > 0 ? "inf" : "-inf") +
                  ": the result is not a number there (the data or plan cannot give it); refused, nothing written");
}

}  // namespace gyrocal
