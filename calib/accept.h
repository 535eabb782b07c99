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

// Throws Error(file, line, what): malformed file, unknown key, a bound that is
// not a number, an empty interval.
Limits ReadLimits(const std::string& path);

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

// The Markdown report: a row per limit, the overall verdict, the spec's
// provenance.
std::string AcceptanceReport(const Spec& spec, const std::string& spec_path, const Limits& limits,
                             const Acceptance& acceptance);

}  // namespace gyrocal
