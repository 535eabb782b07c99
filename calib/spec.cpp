#include "calib/spec.h"

#include <algorithm>
#include <cmath>

#include "calib/error.h"
#include "calib/units.h"

namespace gyrocal {

Estimate& Spec::Param(const std::string& key) {
  const int i = ParamIndex(key);
  if (i < 0) throw Error("unknown parameter '" + key + "'");
  return parameters[i];
}
const Estimate& Spec::Param(const std::string& key) const {
  return const_cast<Spec*>(this)->Param(key);
}

ModelBlocks Spec::Blocks() const {
  ModelBlocks b;
  for (size_t i = 0; i < kParams.size(); ++i)
    b.Block(kParams[i].block)[kParams[i].index] = parameters[i].value * kParams[i].file_to_model;
  return b;
}

void Spec::SetBlocks(const ModelBlocks& blocks) {
  for (size_t i = 0; i < kParams.size(); ++i)
    parameters[i].value = FileValue(blocks, static_cast<int>(i));
}

double Spec::FullScale_deg_h() const {
  return full_scale_deg_s ? units::DegSToDegH(*full_scale_deg_s) : 1.0;
}

const Estimate* Spec::Find(const std::string& key) const {
  const int p = ParamIndex(key);
  if (p >= 0) return &parameters[p];
  const int n = NoiseIndexOf(key);
  return n >= 0 ? &noise[n] : nullptr;
}

void AppendWarnings(const std::vector<std::string>& more, std::vector<std::string>* list) {
  for (const std::string& w : more)
    if (std::find(list->begin(), list->end(), w) == list->end()) list->push_back(w);
}

std::vector<std::string> SpecWarnings(const Spec& spec) {
  std::vector<std::string> out;
  AppendWarnings(spec.warnings, &out);
  if (!spec.fit) return out;
  const std::string prefix = kWarningPrefix;
  for (const std::string& n : spec.fit->notes)
    if (n.rfind(prefix, 0) == 0) AppendWarnings({n.substr(prefix.size())}, &out);
  return out;
}

}  // namespace gyrocal
