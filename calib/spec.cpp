#include "calib/spec.h"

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

}  // namespace gyrocal
