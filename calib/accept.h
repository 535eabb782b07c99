// accept.h: acceptance testing of a spec against a procurement limits file
// (DESIGN §4 "Limits").
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "calib/spec.h"

namespace gyrocal {

inline constexpr int kLimitsMajorVersion = 1;

struct Limit {
  std::string key;     // a parameter or noise key of the spec
  std::string text;    // as written: "max_abs: 10", "range: [1, 5]"
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  int line = 0;
};

struct Limits {
  std::string path;
  std::vector<Limit> limits;
  double coverage_k = 2.0;  // guard band: PASS needs value +/- k sigma inside
};

enum class Verdict { kPass, kFail, kInconclusive };
const char* VerdictName(Verdict v);
int ExitCodeOf(Verdict v);  // 0 PASS, 1 FAIL, 3 INCONCLUSIVE

struct LimitResult {
  Limit limit;
  double value = 0;
  std::optional<double> sigma;  // none: judged on the value alone
  double margin = 0;            // distance to the nearest bound, inside > 0 (units of the key)
  std::optional<double> margin_sigmas;
  Verdict verdict = Verdict::kPass;
};

struct Acceptance {
  std::vector<LimitResult> results;
  Verdict overall = Verdict::kPass;
};

// Judges every limit: FAIL when the value is outside, PASS when value +/- k
// sigma is inside, INCONCLUSIVE when that interval straddles a bound. Throws
// Error (naming the limits file line) for a limit on a parameter the spec
// does not hold (undetermined).
Acceptance Judge(const Spec& spec, const Limits& limits);

}  // namespace gyrocal
