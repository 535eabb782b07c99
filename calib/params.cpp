#include "calib/params.h"

#include <cmath>
#include <cstdlib>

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
  s.value = x;
}

void ApplyFreeSetting(const std::string& name, const std::string& where, TermSettings* settings) {
  const int k = KnownParam(name, where);
  TermSetting& s = (*settings)[k];
  if (s.mode == TermMode::kFixed) throw Error(where + ": '" + kParams[k].key + "' is both fixed and freed");
  s.mode = TermMode::kFree;
}

}  // namespace gyrocal
