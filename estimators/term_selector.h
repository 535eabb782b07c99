// term_selector.h: which noise terms an Allan curve supports, the choice
// the noise fit (noise_fit.h) makes among candidate sets of terms, each one
// fitted by allan_term_fit.h. (The calibration fit's test of its optional
// model terms is term_selection.h's.) Internal to the noise fit's sources:
// not installed.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "estimators/allan.h"
#include "estimators/allan_term_fit.h"

namespace gyrocal::noise_fit_detail {

// Chooses the noise terms of one set of points. The points' correlation
// is that of the candidate that fits best (Choose), found by iteration from
// a first fit of all five power-law terms to them as independent points:
// the noise mix at each tau is what the correlation needs, not which terms
// are real. Every subset of the power-law terms is fitted with that
// covariance (generalized least squares); a subset
// counts only when each of its terms is 2 sigma from zero and stands out of
// the Allan variance's own scatter somewhere (MaxVisibility). Of those, the
// one of least chi^2 / c + 6.63 per parameter wins: a term must lower chi^2
// by the 1% point of chi^2(1), as the calibration fit's terms must
// (term_selection.h), with chi^2 scaled by the overdispersion c = max(1,
// chi^2/dof of the candidate that fits best) so that a model that misses the data
// somewhat does not read its misfit as terms. A Gauss-Markov term joins the
// subsets of up to three power-law terms, started at each tau in turn (its
// Allan peak sits at 1.89 T_c).
class TermSelector {
 public:
  // model_filter: the shortest taus were found shaped by the sensor's
  // filter, so its mark past them (FilterDeficit) is fitted with the white
  // term.
  // seed_rho: a correlation of these points already near the one the
  // choice settles on (that of a choice made on the same points and one
  // more): the first, rough round is then skipped.
  TermSelector(const std::vector<AdevPoint>& pts, double rate_to_deg_h, bool model_filter,
               const Eigen::MatrixXd* seed_rho = nullptr);

  // The correlation the choice was made with.
  const Eigen::MatrixXd& Correlation() const { return rho_; }
  // The model error given to each point's ln avar (0 when the best-fitting
  // candidate met the points within chance): its variance.
  double ModelErrorVar() const { return floor_var_; }

  // The best valid fit; without one, the single term that fits best
  // (flagged by its sigma).
  Fit Choose();

  // What the notes say of the choice: the model passed over for the curve's
  // sake, or else another set of terms the data cannot rule out
  // (Alternative; empty when none).
  std::string ChoiceNote(const Fit& chosen) const;

 private:
  // The choice's steps after the candidates are solved (Choose).
  Fit ChooseUnderModelError(const Fit& chosen);
  std::string ModelErrorNote(const Fit& under, const Fit& chosen) const;
  Fit ChooseUnderOverdispersion();
  Fit FloorOverMarkov(const Fit& best);
  double TailChi2(const Fit& f, double tau_from_s) const;
  std::string Alternative(const Fit& chosen) const;

  // The candidates: made, started, solved.
  void SolveCandidates(bool largest_only);
  bool MisfitBeyondChance(const Fit& f) const;
  double ModelErrorFloor(const Fit& f) const;
  const Fit& BestFitting() const;
  static std::vector<double> Avar(const std::vector<AdevPoint>& pts, double rate_to_deg_h);
  Fit StartFit() const;
  void MakeCandidates();
  const Fit* StartFromPowerLaw(Fit* g) const;
  bool WarmStartCutoff(Fit* g) const;
  bool WarmStart(Fit* g) const;
  void SolveAll(const std::vector<size_t>& which, bool both_starts = false);

  // The candidates judged: by their terms, their score, the taus they miss.
  bool Valid(const Fit& fit, double sigmas = 2.0, bool visible = true) const;
  double Score(const Fit& fit) const;
  bool Rival(const Fit& f, const Fit& chosen) const;
  static bool SameTerms(const Fit& a, const Fit& b);
  int MissAt(const Fit& f, size_t i) const;
  int Misses(const Fit& f) const;
  bool MissesTheEndLow(const Fit& f) const;
  Fit MeetingTheCurve(const Fit& best);
  static bool AddsOnlyRise(const Fit& base, const Fit& more);
  bool FlatAlike(const Fit& more) const;
  std::string UnattributedRiseNote(const Fit& best, const Fit& rise) const;
  static std::string TermNames(const Fit& f);
  bool BestValid(Fit* best);
  Fit BestSingleTerm();

  const std::vector<AdevPoint>& pts_;
  const double rate_to_deg_h_;
  const std::vector<double> avar_;
  std::string curve_choice_;
  const bool model_filter_;
  const Fit start_;
  const bool seeded_;
  Eigen::MatrixXd rho_;
  std::unique_ptr<Points> points_;
  double overdispersion_ = 1.0;
  double floor_var_ = 0;
  std::vector<Fit> cands_;
  std::array<size_t, 1 << kPowerTerms> power_of_mask_{};
};

}  // namespace gyrocal::noise_fit_detail
