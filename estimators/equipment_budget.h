// equipment_budget.h: the test equipment's share of each fitted sigma.
//
// The plan's `equipment` gives standard uncertainties (type B) of the rate
// table's rate (relative, and an offset), of its level (a tilt about each
// horizontal axis) and of the chamber's temperature. Each is propagated
// through the fit: the bins are changed as that equipment error would
// change them, fitted again with the same terms, and the shift of each
// parameter is its share (the fit is linear in these, so the shift is the
// Jacobian's propagation). The combined sigma is the root sum of squares of
// the data's own (type A) and every share; the covariance adds each shift's
// outer product.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "estimators/fit.h"

namespace gyrocal {

// The shares of every equipment term the plan gives (empty without one).
std::vector<BudgetTerm> EquipmentBudget(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                        const Spec* nominal, double full_scale_deg_h, const FitOptions& options);

// The shares of the terms the fit held at a value it does not know exactly:
// each undetermined parameter (held at 0, or at the nominal's value), moved
// by its standard uncertainty (the nominal's sigma where it gives one, else
// its grade's plausible range read as a rectangular distribution, a/sqrt(3))
// and the data fitted again with the same terms. Named "held: KEY".
// A held term's standard uncertainty (file units): the nominal's sigma
// where it gives one, else the grade's plausible range as a rectangular
// distribution, a/sqrt(3) (GUM 4.3.7).
double HeldTermUncertainty(int k, const Spec* nominal, Grade grade);

std::vector<BudgetTerm> HeldTermsBudget(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                        const Spec* nominal, double full_scale_deg_h, const FitOptions& options);

// The fit note that says what was held and how much it moves each figure
// (empty without held terms).
std::string HeldTermsNote(const std::vector<BudgetTerm>& held, const FitResult& fit);

// The shares a fit of the plan would give, for plan check: the plan's bins
// at the spec's values, fitted with the parameters `estimated` free and the
// others held at the spec's, then each equipment term as above.
std::vector<BudgetTerm> PredictedEquipmentBudget(const Plan& plan, const Spec& spec, const ObservationOptions& options,
                                                 const std::array<bool, kParams.size()>& estimated);

// Combines the shares into the spec's sigmas and covariance, and records the
// budget as the spec's `uncertainty_budget`: per determined parameter its
// type A sigma, each term's share and the combined sigma.
void ApplyBudget(const std::vector<BudgetTerm>& budget, Spec* spec);

// The test conditions the spec rests on, from the plan, as the spec's
// `test_conditions` section: site latitude, sample rate, the table rates and
// temperature setpoints, the stations' total and the Allan stations'
// durations, and the equipment's uncertainties.
void RecordTestConditions(const Plan& plan, Spec* spec);

}  // namespace gyrocal
