#include "estimators/equipment_budget.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "calib/frames.h"
#include "calib/kinematics.h"
#include "calib/units.h"
#include "estimators/residuals.h"

namespace gyrocal {

namespace {

using BinChange = std::function<void(const Station&, Bin*)>;

// The final fit's terms held as they were chosen: kept ones estimated,
// dropped ones held, so that a small change of the data cannot change the
// model (and jump).
FitOptions SameTerms(const FitResult& fit, FitOptions options) {
  options.select_terms = false;
  for (int k = kNumCoreParams; k < kNumParams; ++k) {
    if (options.terms[k].mode != TermMode::kAuto) continue;
    if (fit.id.is_determined[k]) {
      options.terms[k].mode = TermMode::kFree;
    } else {
      options.terms[k].mode = TermMode::kFixed;
      options.terms[k].value = FileValue(fit.blocks, k);
    }
  }
  return options;
}

// The table's rate in the bin (the measured one where the data has it).
double TableRate_deg_s(const Station& st, const Bin& b) { return b.table_rate_deg_s.value_or(st.table_rate_deg_s); }

// The shift of every parameter when each bin is changed as `change` does.
std::array<double, kParams.size()> Shift(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                         const Spec* nominal, double full_scale_deg_h, const FitOptions& same,
                                         const BinChange& change) {
  std::vector<Bin> changed = bins;
  for (Bin& b : changed) change(plan.stations[b.station], &b);
  const FitResult moved = FitBins(plan, changed, nominal, plan.T_ref_C, full_scale_deg_h, same);
  std::array<double, kParams.size()> shift{};
  if (!moved.converged) return shift;
  for (int k : fit.id.determined) shift[k] = FileValue(moved.blocks, k) - FileValue(fit.blocks, k);
  return shift;
}

// A level error phi_L (rad, about a horizontal axis of L) turns the Earth
// rate as the case sees it: a static station's by C0^T (phi x Omega); on a
// turning table only its part along the table axis survives the average.
BinChange Tilt(const Plan& plan, const Eigen::Vector3d& phi_L) {
  const Eigen::Vector3d d_earth_L = phi_L.cross(EarthRate_L_deg_h(plan.latitude_deg));
  return [d_earth_L](const Station& st, Bin* b) {
    if (st.table_rate_deg_s == 0.0) {
      b->omega_RA_deg_h += st.C_L_RA0.transpose() * d_earth_L;
    } else {
      const Eigen::Vector3d u_RA = st.C_L_RA0.transpose() * st.table_axis_L;
      b->omega_RA_deg_h += u_RA * st.table_axis_L.dot(d_earth_L);
    }
  };
}

// The shift of every determined parameter when the held term k sits at
// `value` instead of where the fit held it.
std::array<double, kParams.size()> HeldShift(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                             const Spec* nominal, double full_scale_deg_h, FitOptions same, int k,
                                             double value) {
  same.terms[k].mode = TermMode::kFixed;
  same.terms[k].value = value;
  return Shift(plan, bins, fit, nominal, full_scale_deg_h, same, [](const Station&, Bin*) {});
}


// A core parameter the data do not determine (held at 0 or the nominal's
// value), or an optional term held at a non-zero nominal value. An optional
// term the plan does not test, held at 0, is not one: the figures are then
// those of the model without it, and the spec says the term was not tested.
bool IsHeldUnknown(const FitResult& fit, int k) {
  if (fit.id.is_determined[k] || fit.fixed[k] || fit.off[k] || fit.tests[k].dropped) return false;
  return IsCoreParam(k) || FileValue(fit.blocks, k) != 0.0;
}

}  // namespace

namespace {

// The shares of the terms `held` (kParams indices), each moved by its
// uncertainty on both sides.
std::vector<BudgetTerm> HeldShares(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                   const Spec* nominal, double full_scale_deg_h, const FitOptions& same,
                                   const std::vector<int>& held) {
  std::vector<BudgetTerm> out;
  for (int k : held) {
    const double value = FileValue(fit.blocks, k), u = HeldTermUncertainty(k, nominal, plan.grade);
    // Both sides: a term that enters to second order (theta's cos loss in
    // eps_K) moves a figure the same way at +u and -u.
    const auto plus = HeldShift(plan, bins, fit, nominal, full_scale_deg_h, same, k, value + u);
    const auto minus = HeldShift(plan, bins, fit, nominal, full_scale_deg_h, same, k, value - u);
    BudgetTerm t{std::string("held: ") + kParams[k].key, u, {}};
    bool moves = false;
    for (int j : fit.id.determined) {
      const double linear = 0.5 * (plus[j] - minus[j]), second = 0.5 * (plus[j] + minus[j]);
      t.shift[j] = std::copysign(std::hypot(linear, second), linear);
      moves = moves || (fit.sigma[j] && std::abs(t.shift[j]) > 1e-3 * *fit.sigma[j]);
    }
    if (moves) out.push_back(t);
  }
  return out;
}

}  // namespace

double HeldTermUncertainty(int k, const Spec* nominal, Grade grade) {
  if (nominal && nominal->parameters[k].sigma && *nominal->parameters[k].sigma > 0)
    return *nominal->parameters[k].sigma;
  return PlausibleAbs(k, grade) / std::sqrt(3.0);
}

std::vector<BudgetTerm> HeldTermsBudget(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                        const Spec* nominal, double full_scale_deg_h, const FitOptions& options) {
  if (!fit.converged) return {};
  std::vector<int> held;
  for (int k = 0; k < kNumParams; ++k)
    if (IsHeldUnknown(fit, k)) held.push_back(k);
  return HeldShares(plan, bins, fit, nominal, full_scale_deg_h, SameTerms(fit, options), held);
}

std::string HeldTermsNote(const std::vector<BudgetTerm>& held, const FitResult& fit) {
  if (held.empty()) return "";
  std::string note = "held terms in the sigmas (type B):";
  char buf[160];
  for (const BudgetTerm& t : held) {
    const int k = ParamIndex(t.name.substr(6));
    std::snprintf(buf, sizeof buf, " %s held at %.6g %s, not determined by the data (u %.4g %s) moves", kParams[k].key,
                  FileValue(fit.blocks, k), kParams[k].unit, t.u, kParams[k].unit);
    note += buf;
    const char* sep = " ";
    for (int j : fit.id.determined) {
      std::snprintf(buf, sizeof buf, "%s%s by %.3g %s", sep, kParams[j].key, std::abs(t.shift[j]), kParams[j].unit);
      note += buf;
      sep = ", ";
    }
    note += ";";
  }
  note.back() = '.';
  return note + " u is the nominal's sigma where given, else the grade's plausible range / sqrt(3); a nominal with "
                "a sigma for the term narrows it";
}

std::vector<BudgetTerm> EquipmentBudget(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                        const Spec* nominal, double full_scale_deg_h, const FitOptions& options) {
  std::vector<BudgetTerm> out;
  const Equipment& e = plan.equipment;
  if (!e.Any() || !fit.converged) return out;
  const FitOptions same = SameTerms(fit, options);
  const auto add = [&](const char* name, double u, const BinChange& change) {
    out.push_back({name, u, Shift(plan, bins, fit, nominal, full_scale_deg_h, same, change)});
  };
  if (e.table_rate_ppm)
    add("table_rate_ppm", *e.table_rate_ppm, [&](const Station& st, Bin* b) {
      b->omega_RA_deg_h += 1e-6 * *e.table_rate_ppm * units::DegSToDegH(TableRate_deg_s(st, *b)) *
                           StationKinematics(plan, st).TableAxis_RA();
    });
  if (e.table_rate_offset_deg_s)
    add("table_rate_offset_deg_s", *e.table_rate_offset_deg_s, [&](const Station& st, Bin* b) {
      if (st.table_rate_deg_s != 0.0)
        b->omega_RA_deg_h += units::DegSToDegH(*e.table_rate_offset_deg_s) * StationKinematics(plan, st).TableAxis_RA();
    });
  if (e.tilt_mrad) {
    const double phi = 1e-3 * *e.tilt_mrad;
    add("tilt_mrad (about east)", *e.tilt_mrad, Tilt(plan, Eigen::Vector3d(phi, 0, 0)));
    add("tilt_mrad (about north)", *e.tilt_mrad, Tilt(plan, Eigen::Vector3d(0, phi, 0)));
  }
  if (e.temperature_C)
    add("temperature_C", *e.temperature_C, [&](const Station&, Bin* b) { b->temp_mean_C += *e.temperature_C; });
  return out;
}

std::vector<BudgetTerm> PredictedEquipmentBudget(const Plan& plan, const Spec& spec, const ObservationOptions& options,
                                                 const std::array<bool, kParams.size()>& estimated) {
  if (!plan.equipment.Any()) return {};
  std::vector<Bin> bins = PredictedBins(plan, options);
  const ModelBlocks m = spec.Blocks();
  const double full_scale_deg_h = units::DegSToDegH(FullScaleFor_deg_s(plan, &spec));
  for (Bin& b : bins) b.mean_output_deg_h = PredictBin_deg_h(m.sf, m.bias, m.mis, b, spec.T_ref_C, full_scale_deg_h);
  FitOptions fit_options;
  fit_options.select_terms = false;
  for (int k = 0; k < kNumParams; ++k) {
    fit_options.terms[k].mode = estimated[k] ? TermMode::kFree : TermMode::kFixed;
    fit_options.terms[k].value = spec.parameters[k].value;
  }
  const FitResult fit = FitBins(plan, bins, &spec, spec.T_ref_C, full_scale_deg_h, fit_options);
  return EquipmentBudget(plan, bins, fit, &spec, full_scale_deg_h, fit_options);
}

namespace {

// A term's shift of a covariance entry: none for one that is not a model
// parameter (thermal_lag_s, which no share moves).
double ShiftOf(const BudgetTerm& t, const std::string& key) {
  const int k = ParamIndex(key);
  return k >= 0 ? t.shift[k] : 0.0;
}

}  // namespace

void ApplyBudget(const std::vector<BudgetTerm>& budget, Spec* spec) {
  if (budget.empty()) return;
  nlohmann::ordered_json section = nlohmann::ordered_json::object();
  CovarianceSection* cov = spec->covariance ? &*spec->covariance : nullptr;
  for (size_t k = 0; k < kParams.size(); ++k) {
    Estimate& p = spec->parameters[k];
    if (p.undetermined || !p.sigma || p.fixed || p.not_significant) continue;
    nlohmann::ordered_json row = {{"type_a", *p.sigma}};
    double sum2 = *p.sigma * *p.sigma;
    for (const BudgetTerm& t : budget) {
      row[t.name] = std::abs(t.shift[k]);
      sum2 += t.shift[k] * t.shift[k];
    }
    p.sigma = std::sqrt(sum2);
    row["combined"] = *p.sigma;
    section[kParams[k].key] = row;
  }
  // The lag is profiled apart from the parameters, from the bias's time
  // course over ramps and soaks; every share is a constant offset of a
  // station's rate, temperature or attitude, which carries no timing, so
  // its sigma is its type A alone.
  const std::optional<Estimate>& lag = spec->thermal_lag;
  if (lag && lag->sigma && !lag->undetermined && !lag->fixed)
    section[kThermalLag.key] = {{"type_a", *lag->sigma}, {"combined", *lag->sigma}};
  if (cov)
    for (const BudgetTerm& t : budget)
      for (size_t a = 0; a < cov->parameters.size(); ++a)
        for (size_t b = 0; b < cov->parameters.size(); ++b)
          cov->matrix(a, b) += ShiftOf(t, cov->parameters[a]) * ShiftOf(t, cov->parameters[b]);
  bool held = false;
  for (const BudgetTerm& t : budget) held = held || t.name.rfind("held: ", 0) == 0;
  const char* note = held ? "1-sigma shares: type_a from the data, then each equipment term's and each held term's "
                            "(type B, the plan's equipment, or a term the data do not determine moved by its "
                            "uncertainty, propagated through the fit), combined = root sum of squares; every sigma "
                            "and the covariance include them"
                          : "1-sigma shares: type_a from the data, then each equipment term's (type B, "
                            "the plan's equipment propagated through the fit), combined = root sum of "
                            "squares; every sigma and the covariance include them";
  std::string text = note;
  if (section.contains(kThermalLag.key))
    text += "; thermal_lag_s is its type A alone: it is measured from the bias's time course, which no constant "
            "offset of a station's rate, temperature or attitude moves";
  nlohmann::ordered_json doc = {{"note", text}, {"parameters", section}};
  spec->extra.emplace_back("uncertainty_budget", doc.dump());
}

void RecordTestConditions(const Plan& plan, Spec* spec) {
  std::vector<double> rates, temps;
  double total_s = 0, allan_s = 0;
  for (const Station& st : plan.stations) {
    rates.push_back(st.table_rate_deg_s);
    temps.push_back(st.temp_C);
    total_s += st.duration_s;
    if (st.allan) allan_s += st.duration_s;
  }
  const auto distinct = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  nlohmann::ordered_json c = {{"site_latitude_deg", plan.latitude_deg},
                              {"sample_rate_hz", plan.sample_rate_hz},
                              {"stations", plan.stations.size()},
                              {"table_rates_deg_s", distinct(rates)},
                              {"temperatures_C", distinct(temps)},
                              {"duration_s", total_s},
                              {"allan_station_s", allan_s},
                              {"grade", GradeName(plan.grade)}};
  const Equipment& e = plan.equipment;
  nlohmann::ordered_json eq = nlohmann::ordered_json::object();
  if (e.table_rate_ppm) eq["table_rate_ppm"] = *e.table_rate_ppm;
  if (e.table_rate_offset_deg_s) eq["table_rate_offset_deg_s"] = *e.table_rate_offset_deg_s;
  if (e.tilt_mrad) eq["tilt_mrad"] = *e.tilt_mrad;
  if (e.temperature_C) eq["temperature_C"] = *e.temperature_C;
  c["equipment"] = eq.empty() ? nlohmann::ordered_json("not given") : eq;
  spec->extra.emplace_back("test_conditions", c.dump());
}

}  // namespace gyrocal
