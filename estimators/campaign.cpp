#include "estimators/campaign.h"

#include <algorithm>

#include "calib/units.h"
#include "estimators/noise_fit.h"

namespace gyrocal {

namespace {

// Noise terms from the longest `allan: true` station of the run.
std::optional<AllanNoise> AnalyseAllanStation(const Plan& plan, Observations* run, int threads) {
  auto& samples = run->allan;
  auto longest = std::max_element(samples.begin(), samples.end(), [](const auto& a, const auto& b) {
    return a.rate_deg_h.size() < b.rate_deg_h.size();
  });
  if (longest == samples.end() || longest->rate_deg_h.size() < 3) return std::nullopt;
  AllanNoise allan;
  allan.station = plan.stations[longest->station].id;
  allan.fit = AnalyseRate(std::move(longest->rate_deg_h), longest->tau0_s, threads);
  return allan;
}

}  // namespace

CampaignFit FitCampaign(const CampaignInputs& in, std::vector<Observations> observations) {
  const Plan& plan = *in.plan;
  const double full_scale_deg_s = FullScaleFor_deg_s(plan, in.nominal);
  CampaignFit out;
  for (Observations& obs : observations) {
    RunFit run;
    run.observations = std::move(obs);
    run.fit = FitBins(plan, run.observations.bins, in.nominal, plan.T_ref_C, units::DegSToDegH(full_scale_deg_s),
                      in.options);
    if (!run.fit.converged) {
      out.failed_data_path = run.observations.data_path;
      out.solver_report = run.fit.solver_report;
      return out;
    }
    out.runs.push_back(std::move(run));
  }
  out.converged = true;
  out.estimate = CombineRuns(out.runs, in.nominal);
  out.allan = AnalyseAllanStation(plan, &out.runs.front().observations, in.allan_threads);
  out.spec = MakeFittedSpec(plan, in.nominal, out.runs, out.estimate, full_scale_deg_s, in.provenance, in.options,
                            out.allan ? &*out.allan : nullptr);
  return out;
}

}  // namespace gyrocal
