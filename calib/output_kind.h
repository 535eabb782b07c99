// output_kind.h: the kinds of gyro output a data file may hold (a rate in
// one of three units, an angle increment or pulse counts per sample) and
// their conversion to and from a rate in deg/h.
#pragma once

#include <optional>
#include <string_view>

namespace gyrocal {

// The output column of a data file.
enum class OutputKind { kRateDegS, kRateDegH, kRateRadS, kDthetaDeg, kPulses };
struct OutputKindInfo {
  OutputKind kind;
  const char* column;
  bool increment;  // per-sample increment (angle or counts) rather than a rate
};
inline constexpr OutputKindInfo kOutputKinds[] = {
    {OutputKind::kRateDegS, "rate_deg_s", false}, {OutputKind::kRateDegH, "rate_deg_h", false},
    {OutputKind::kRateRadS, "rate_rad_s", false}, {OutputKind::kDthetaDeg, "dtheta_deg", true},
    {OutputKind::kPulses, "pulses", true},
};
const OutputKindInfo& InfoOf(OutputKind kind);
std::optional<OutputKind> OutputKindFromColumn(std::string_view column);

// Output value of one sample -> rate in deg/h. Increments need the sample
// interval dt_s; pulses also S0.
double OutputToRate_deg_h(OutputKind kind, double value, double dt_s, double S0_arcsec_per_pulse);
double RateToOutput(OutputKind kind, double rate_deg_h, double dt_s, double S0_arcsec_per_pulse);

}  // namespace gyrocal
