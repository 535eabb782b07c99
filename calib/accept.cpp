#include "calib/accept.h"

#include <cmath>
#include <cstdio>

#include "calib/error.h"

namespace gyrocal {

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "PASS";
    case Verdict::kFail: return "FAIL";
    case Verdict::kInconclusive: return "INCONCLUSIVE";
  }
  return "?";
}

int ExitCodeOf(Verdict v) { return v == Verdict::kPass ? 0 : v == Verdict::kFail ? 1 : 3; }

Acceptance Judge(const Spec& spec, const Limits& limits) {
  Acceptance a;
  bool any_fail = false, any_inconclusive = false;
  for (const Limit& lim : limits.limits) {
    const Estimate* e = spec.Find(lim.key);
    if (!e || e->undetermined)
      throw Error(limits.path, lim.line,
                  "limit on '" + lim.key + "', which the spec does not hold (undetermined): no verdict can be given");
    LimitResult r;
    r.limit = lim;
    r.value = e->value;
    r.sigma = e->sigma;
    r.margin = std::min(r.value - lim.lo, lim.hi - r.value);
    const double k = limits.coverage_k;
    if (r.sigma && *r.sigma > 0) r.margin_sigmas = r.margin / *r.sigma;
    if (r.value < lim.lo || r.value > lim.hi) {
      r.verdict = Verdict::kFail;
    } else if (!r.sigma || (r.value - k * *r.sigma >= lim.lo && r.value + k * *r.sigma <= lim.hi)) {
      r.verdict = Verdict::kPass;
    } else {
      r.verdict = Verdict::kInconclusive;
    }
    any_fail = any_fail || r.verdict == Verdict::kFail;
    any_inconclusive = any_inconclusive || r.verdict == Verdict::kInconclusive;
    a.results.push_back(r);
  }
  a.overall = any_fail ? Verdict::kFail : any_inconclusive ? Verdict::kInconclusive : Verdict::kPass;
  return a;
}

}  // namespace gyrocal
