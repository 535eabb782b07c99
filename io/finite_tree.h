// finite_tree.h: no file is written holding NaN or inf where a number is due.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace gyrocal {

// Throws Error(path) naming the first number in the tree that is NaN or
// infinite by its key path ("gyro.x.eps_K_ppm.sigma is nan"), so a spec,
// table or export that would carry it is refused and nothing written.
// nlohmann writes NaN as null; this is the check before that happens.
void RequireFiniteNumbers(const nlohmann::ordered_json& tree, const std::string& path);

}  // namespace gyrocal
