#include "calib/params.h"

#include <algorithm>
#include <string>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>

#include "calib/error.h"

namespace gyrocal {

int ParamIndex(const std::string& key) {
  for (size_t i = 0; i < kParams.size(); ++i)
    if (key == kParams[i].key) return static_cast<int>(i);
  return -1;
}

int NoiseIndexOf(const std::string& key) {
  for (size_t i = 0; i < kNoise.size(); ++i)
    if (key == kNoise[i].key) return static_cast<int>(i);
  return -1;
}

const char* UnitOfKey(const std::string& key) {
  const int p = ParamIndex(key);
  if (p >= 0) return kParams[p].unit;
  const int n = NoiseIndexOf(key);
  return n >= 0 ? kNoise[n].unit : "";
}

const char* GradeName(Grade g) {
  switch (g) {
    case Grade::kNavigation: return "navigation";
    case Grade::kTactical: return "tactical";
    case Grade::kIndustrial: return "industrial";
    case Grade::kConsumer: return "consumer";
  }
  return "?";
}

bool ParseGrade(const std::string& text, Grade* g) {
  for (Grade c : {Grade::kNavigation, Grade::kTactical, Grade::kIndustrial, Grade::kConsumer})
    if (text == GradeName(c)) {
      *g = c;
      return true;
    }
  return false;
}

const char* GSensitivityName(GSensitivity g) {
  return g == GSensitivity::kNone ? "none" : g == GSensitivity::kLinear ? "linear" : "quadratic";
}

bool ParseGSensitivity(const std::string& text, GSensitivity* g) {
  for (GSensitivity c : {GSensitivity::kNone, GSensitivity::kLinear, GSensitivity::kQuadratic})
    if (text == GSensitivityName(c)) {
      *g = c;
      return true;
    }
  return false;
}

GSensitivity DefaultGSensitivity(Grade grade) {
  return grade == Grade::kIndustrial || grade == Grade::kConsumer ? GSensitivity::kLinear : GSensitivity::kNone;
}

void ApplyGSensitivity(GSensitivity g, TermSettings* settings) {
  for (int k = kFirstGParam; k < static_cast<int>(kParams.size()); ++k) {
    const bool quadratic = k >= kFirstGParam + kNumGTerms;
    const bool in_model = g == GSensitivity::kQuadratic || (g == GSensitivity::kLinear && !quadratic);
    (*settings)[k] = TermSetting{in_model ? TermMode::kAuto : TermMode::kOff, std::nullopt};
  }
}

double PlausibleAbs(int param, Grade g) {
  const ParamInfo& p = kParams[param];
  const bool industrial = g == Grade::kIndustrial, consumer = g == Grade::kConsumer;
  if (!industrial && !consumer) return p.plausible_abs;
  const bool misalignment = p.block == Block::kMisalignment;
  const bool scale_factor = p.block == Block::kScaleFactor && param != ParamIndex("eps_K_T1_ppm_per_C");
  const double factor = misalignment ? (consumer ? 5 : 2) : scale_factor ? (consumer ? 10 : 3) : (consumer ? 100 : 10);
  return p.plausible_abs * factor;
}

const NumberRange& InputRange(const char* key) {
  for (const NumberRange& r : kInputRanges)
    if (std::string(key) == r.key) return r;
  throw std::logic_error(std::string("no input range for '") + key + "'");
}

NumberRange ParamLoadRange(int param) {
  double a = 10 * PlausibleAbs(param, Grade::kConsumer);
  // A scale-factor term of -1e6 ppm divides by zero (1 + 1e-6 eps_K = 0):
  // half the gain or twice it is past any real gyro already.
  if (std::string(kParams[param].unit) == "ppm") a = std::min(a, 5e5);
  return NumberRange{kParams[param].key, -a, a, false, kParams[param].unit};
}

NumberRange NoiseLoadRange(int noise) {
  return NumberRange{kNoise[noise].key, 0, kNoise[noise].load_max, false, kNoise[noise].unit};
}

std::string RangeText(const NumberRange& r) {
  char b[96];
  std::snprintf(b, sizeof b, "%c%g, %g]%s%s", r.min_open ? '(' : '[', r.min, r.max, *r.unit ? " " : "", r.unit);
  return b;
}

namespace {

int KnownParam(const std::string& name, const std::string& where) {
  const int k = ParamIndex(name);
  if (k >= 0) return k;
  std::string known;
  for (const ParamInfo& p : kParams) known += std::string(known.empty() ? "" : ", ") + p.key;
  throw Error(where + ": '" + name + "' is not a model parameter (known: " + known + ")");
}

}  // namespace

void ApplyFixSetting(const std::string& text, const std::string& where, TermSettings* settings) {
  const size_t eq = text.find('=');
  const int k = KnownParam(text.substr(0, eq), where);
  TermSetting& s = (*settings)[k];
  if (s.mode == TermMode::kFree) throw Error(where + ": '" + kParams[k].key + "' is both fixed and freed");
  s.mode = TermMode::kFixed;
  s.value.reset();
  if (eq == std::string::npos) return;
  const std::string v = text.substr(eq + 1);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x))
    throw Error(where + ": '" + text + "': the value after '=' is not a number (" + kParams[k].unit + ")");
  const NumberRange range = ParamLoadRange(k);  // as a file's value is checked
  if (!InRange(x, range))
    throw Error(where + ": '" + text + "': " + kParams[k].key + " must lie in " + RangeText(range) +
                " (a unit or sign slip?)");
  s.value = x;
}

void ApplyFreeSetting(const std::string& name, const std::string& where, TermSettings* settings) {
  const int k = KnownParam(name, where);
  TermSetting& s = (*settings)[k];
  if (s.mode == TermMode::kFixed) throw Error(where + ": '" + kParams[k].key + "' is both fixed and freed");
  s.mode = TermMode::kFree;
}

void RefuseRepeatedTerms(const std::vector<GivenSetting>& settings) {
  std::map<std::string, std::string> seen;  // name -> where it was first given
  for (const GivenSetting& s : settings) {
    const std::string name = s.text.substr(0, s.text.find('='));
    const auto [it, fresh] = seen.emplace(name, s.where);
    if (!fresh)
      throw Error(s.where + ": '" + name + "' is given twice (" + it->second + " and " + s.where +
                  "); give each term once");
  }
}

}  // namespace gyrocal
