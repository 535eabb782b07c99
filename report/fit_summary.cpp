#include "report/fit_summary.h"

#include "calib/triad.h"

#include <cstdio>

#include "report/escape.h"
#include "report/noise_table.h"
#include "report/rounding.h"

namespace gyrocal {

namespace {

const char* LossName(FitOptions::Loss loss) {
  switch (loss) {
    case FitOptions::Loss::kHuber: return "huber";
    case FitOptions::Loss::kCauchy: return "cauchy";
    default: return "none";
  }
}

// The stations whose data the fit found faulty, under the table.
std::string FaultLine(const Spec& spec) {
  if (!spec.fit || spec.fit->per_run.empty()) return "";
  std::string out;
  for (const StationFitRow& s : spec.fit->per_run.front().stations) {
    const StationFaults& f = s.faults;
    std::string what;
    if (f.outliers > f.clipped) what += std::to_string(f.outliers - f.clipped) + " outliers left in";
    if (f.clipped > 0) what += (what.empty() ? "" : ", ") + std::to_string(f.clipped) + " clipped";
    if (!f.gaps_s.empty()) what += (what.empty() ? "" : ", ") + std::to_string(f.gaps_s.size()) + " gap(s)";
    if (!f.excluded_s.empty()) what += (what.empty() ? "" : ", ") + std::to_string(f.excluded_s.size()) + " span(s) excluded";
    if (!what.empty()) out += (out.empty() ? "" : "; ") + PlainText(s.id) + " (" + what + ")";
  }
  return out.empty() ? "" : "data faults (see the notes): " + out + "\n";
}

// The optional terms the fit tested (first run), each with its z in the
// last fit that included it.
std::string TermTestLine(const FitResult& f, const FitOptions& options, int triad_axis) {
  if (!options.select_terms) return "every optional term the plan determines estimated (--all-terms: no test)\n";
  std::string kept, dropped;
  char term[96];
  for (int k = kNumCoreParams; k < kNumParams; ++k) {
    const TermTest& t = f.tests[k];
    if (!t.tested) continue;
    const std::string key = ParamKeys{triad_axis}.KeyOf(k);
    std::snprintf(term, sizeof term, "%s (z %.1f)", key.c_str(), t.z);
    std::string& list = t.dropped ? dropped : kept;
    list += (list.empty() ? "" : ", ") + std::string(term);
  }
  if (kept.empty() && dropped.empty()) return "";
  return "optional terms tested (likelihood ratio, kept when |z| >= 2.58: 1% false alarm per term): kept " +
         (kept.empty() ? std::string("none") : kept) + "; dropped " + (dropped.empty() ? std::string("none") : dropped) +
         "\n";
}

}  // namespace

std::string NoiseLine(const std::string& source, const std::array<Estimate, kNoiseSize>& terms) {
  std::string out = "noise terms from " + source + " (Allan analysis):";
  bool any = false;
  char term[160];
  for (int k = 0; k < kNoiseSize; ++k)
    if (!terms[k].undetermined) {
      std::snprintf(term, sizeof term, "%s %s = %s %s", any ? ";" : "", kNoise[k].key,
                    ValueWithSigma(terms[k].value, terms[k].sigma).c_str(), kNoise[k].unit);
      out += term;
      any = true;
    }
  const std::string bounds = NoiseBoundsText(terms);
  return out + (any ? "" : " none detected") + (bounds.empty() ? "" : "; " + bounds) + "\n";
}

std::string FitSummaryText(const CampaignFit& campaign, const FitOptions& options, int triad_axis) {
  std::string out;
  char line[256];
  const FitResult& f = campaign.runs.front().fit;
  if (campaign.runs.size() == 1) {
    std::snprintf(line, sizeof line, "chi2/dof = %.3f (%d residuals, %d parameters)%s\n",
                  f.dof > 0 ? f.chi2 / f.dof : 0.0, f.residuals, static_cast<int>(f.id.determined.size()),
                  f.sigma_scale > 1 ? "; sigmas inflated by sqrt(chi2/dof): the noise model was too optimistic" : "");
  } else {
    std::snprintf(line, sizeof line, "%zu runs; bias repeatability %.4g deg/h, scale-factor repeatability %.4g ppm\n",
                  campaign.runs.size(), campaign.estimate.bias_repeatability_deg_h.value_or(0),
                  campaign.estimate.eps_K_repeatability_ppm.value_or(0));
  }
  out += line;
  out += TermTestLine(f, options, triad_axis);
  if (campaign.allan) out += NoiseLine("station " + PlainText(campaign.allan->station), campaign.allan->fit.terms);
  out += FaultLine(campaign.spec);
  if (options.loss != FitOptions::Loss::kNone) {
    std::string down;
    for (const auto& s : f.stations)
      if (s.downweighted) down += (down.empty() ? "" : ", ") + PlainText(s.id);
    out += std::string("down-weighted by the ") + LossName(options.loss) + " loss: " + (down.empty() ? "none" : down) +
           "\n";
  }
  return out;
}

}  // namespace gyrocal
