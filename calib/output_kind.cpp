#include "calib/output_kind.h"

#include "calib/units.h"

namespace gyrocal {

const OutputKindInfo& InfoOf(OutputKind kind) { return kOutputKinds[static_cast<int>(kind)]; }

std::optional<OutputKind> OutputKindFromColumn(std::string_view column) {
  for (const auto& k : kOutputKinds)
    if (column == k.column) return k.kind;
  return std::nullopt;
}

double OutputToRate_deg_h(OutputKind kind, double value, double dt_s, double S0_arcsec_per_pulse) {
  switch (kind) {
    case OutputKind::kRateDegS: return units::DegSToDegH(value);
    case OutputKind::kRateDegH: return value;
    case OutputKind::kRateRadS: return units::RadSToDegH(value);
    case OutputKind::kDthetaDeg: return units::DegSToDegH(value / dt_s);
    case OutputKind::kPulses: return units::DegSToDegH(value * units::ArcsecToDeg(S0_arcsec_per_pulse) / dt_s);
  }
  return 0.0;
}

double RateToOutput(OutputKind kind, double rate_deg_h, double dt_s, double S0_arcsec_per_pulse) {
  switch (kind) {
    case OutputKind::kRateDegS: return units::DegHToDegS(rate_deg_h);
    case OutputKind::kRateDegH: return rate_deg_h;
    case OutputKind::kRateRadS: return units::DegHToRadS(rate_deg_h);
    case OutputKind::kDthetaDeg: return units::DegHToDegS(rate_deg_h) * dt_s;
    case OutputKind::kPulses: return units::DegHToDegS(rate_deg_h) * dt_s / units::ArcsecToDeg(S0_arcsec_per_pulse);
  }
  return 0.0;
}

}  // namespace gyrocal
